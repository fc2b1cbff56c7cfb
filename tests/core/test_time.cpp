#include "activesense/core/time.hpp"

#include <cstdint>
#include <limits>

#include <catch2/catch.hpp>

using activesense::core::Duration;
using activesense::core::InvalidArgument;
using activesense::core::seconds_between;
using activesense::core::Stamp;
using activesense::core::to_seconds;

TEST_CASE("stamps are int64 nanoseconds", "[core][time]") {
  const Stamp a(1'000'000'000);
  const Stamp b = a + Duration(40'000'000);
  CHECK(b.ns() == 1'040'000'000);
  CHECK((b - a).count() == 40'000'000);
  CHECK(a < b);
  CHECK(b >= a);
  CHECK(a != b);
  CHECK((b - Duration(40'000'000)) == a);
  CHECK(seconds_between(a, b) == Approx(0.04));
  CHECK(seconds_between<float>(b, a) == Approx(-0.04f));
  CHECK(to_seconds(Duration(1)) == Approx(1e-9));
  CHECK(a.seconds() == Approx(1.0));
}

TEST_CASE("stamps keep nanosecond precision far from the epoch", "[core][time]") {
  // A Unix time in 2026: a double of seconds cannot hold it to the nanosecond, the stamp can.
  const Stamp a(1'797'000'000'123'456'789);
  const Stamp b(1'797'000'000'123'456'790);
  CHECK((b - a).count() == 1);
}

TEST_CASE("from_seconds rounds to the nearest nanosecond and rejects bad values", "[core][time]") {
  CHECK(Stamp::from_seconds(1.5).ns() == 1'500'000'000);
  CHECK(Stamp::from_seconds(-2e-9).ns() == -2);
  CHECK_THROWS_AS(Stamp::from_seconds(std::numeric_limits<double>::quiet_NaN()), InvalidArgument);
  CHECK_THROWS_AS(Stamp::from_seconds(std::numeric_limits<double>::infinity()), InvalidArgument);
  CHECK_THROWS_AS(Stamp::from_seconds(1e12), InvalidArgument);
}
