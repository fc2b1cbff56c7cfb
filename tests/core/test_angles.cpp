#include "activesense/core/angles.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using activesense::core::circular_difference;
using activesense::core::circular_distance;
using activesense::core::deg_to_rad;
using activesense::core::pi;
using activesense::core::rad_to_deg;
using activesense::core::two_pi;
using activesense::core::wrap_pi;
using activesense::core::wrap_two_pi;

TEMPLATE_TEST_CASE("wrap_two_pi maps every finite angle into 0 <= a < 2 pi", "[core][angles]", float,
                   double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon() * S(64);
  CHECK(wrap_two_pi(S(0)) == S(0));
  CHECK(wrap_two_pi(two_pi<S>) == Approx(S(0)).margin(eps));
  CHECK(wrap_two_pi(-pi<S> / S(2)) == Approx(S(1.5) * pi<S>).epsilon(eps));
  CHECK(wrap_two_pi(S(7) * pi<S>) == Approx(pi<S>).epsilon(eps * S(8)));
  // A tiny negative angle must not round up to 2 pi, which lies outside the range.
  const S tiny = -std::numeric_limits<S>::denorm_min();
  CHECK(wrap_two_pi(tiny) >= S(0));
  CHECK(wrap_two_pi(tiny) < two_pi<S>);
  for (int i = -2000; i <= 2000; ++i) {
    const S angle = S(i) * S(0.0137);
    const S wrapped = wrap_two_pi(angle);
    REQUIRE(wrapped >= S(0));
    REQUIRE(wrapped < two_pi<S>);
    // The wrapped angle differs from the input by a whole number of turns.
    const S turns = (angle - wrapped) / two_pi<S>;
    REQUIRE(std::abs(turns - std::round(turns)) < S(1e-3));
  }
}

TEMPLATE_TEST_CASE("wrap_pi maps into -pi < a <= pi, with pi itself kept", "[core][angles]", float,
                   double) {
  using S = TestType;
  CHECK(wrap_pi(pi<S>) == pi<S>);
  CHECK(wrap_pi(-pi<S>) == pi<S>);
  CHECK(wrap_pi(S(0.5)) == S(0.5));
  CHECK(wrap_pi(S(-0.5)) == Approx(S(-0.5)));
  for (int i = -3000; i <= 3000; ++i) {
    const S wrapped = wrap_pi(S(i) * S(0.011));
    REQUIRE(wrapped > -pi<S>);
    REQUIRE(wrapped <= pi<S>);
  }
}

TEMPLATE_TEST_CASE("circular difference handles the seam at 0 / 2 pi", "[core][angles]", float,
                   double) {
  using S = TestType;
  const S d = deg_to_rad(S(1));
  CHECK(circular_difference(deg_to_rad(S(1)), deg_to_rad(S(359))) == Approx(S(2) * d));
  CHECK(circular_difference(deg_to_rad(S(359)), deg_to_rad(S(1))) == Approx(S(-2) * d));
  CHECK(circular_distance(deg_to_rad(S(350)), deg_to_rad(S(10))) == Approx(S(20) * d));
  CHECK(circular_distance(S(0), pi<S>) == Approx(pi<S>));
  // Antisymmetric except at exactly pi apart.
  for (int i = 0; i < 360; i += 7) {
    for (int j = 0; j < 360; j += 11) {
      const S a = deg_to_rad(S(i));
      const S b = deg_to_rad(S(j));
      if (i - j == 180 || j - i == 180) continue;
      REQUIRE(circular_difference(a, b) == Approx(-circular_difference(b, a)).margin(1e-5));
    }
  }
}

TEMPLATE_TEST_CASE("degree conversion round-trips", "[core][angles]", float, double) {
  using S = TestType;
  CHECK(deg_to_rad(S(180)) == Approx(pi<S>));
  CHECK(rad_to_deg(pi<S> / S(2)) == Approx(S(90)));
  for (int i = -720; i <= 720; i += 15) {
    REQUIRE(rad_to_deg(deg_to_rad(S(i))) == Approx(S(i)).margin(1e-4));
  }
}

TEMPLATE_TEST_CASE("non-finite angles give NaN, never a wrapped number", "[core][angles]", float,
                   double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  CHECK(std::isnan(wrap_two_pi(nan)));
  CHECK(std::isnan(wrap_two_pi(inf)));
  CHECK(std::isnan(wrap_pi(-inf)));
  CHECK(std::isnan(circular_difference(nan, S(0))));
  CHECK(std::isnan(circular_distance(S(0), inf)));
}
