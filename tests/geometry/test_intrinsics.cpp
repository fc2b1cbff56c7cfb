#include "activesense/geometry/intrinsics.hpp"

#include <limits>

#include <catch2/catch.hpp>

using activesense::core::InvalidArgument;
using activesense::geometry::PinholeIntrinsics;

TEMPLATE_TEST_CASE("intrinsics: camera matrix and sensor bounds", "[geometry][intrinsics]", float, double) {
  using S = TestType;
  const PinholeIntrinsics<S> k{S(800), S(790), S(320), S(240), 640, 480};
  REQUIRE_NOTHROW(k.validate());
  const auto m = k.camera_matrix();
  CHECK(m(0, 0) == S(800));
  CHECK(m(1, 1) == S(790));
  CHECK(m(0, 2) == S(320));
  CHECK(m(1, 2) == S(240));
  CHECK(m(2, 2) == S(1));
  CHECK(m(1, 0) == S(0));
  // Pixel centres run from 0 to width-1; the sensor edges are half a pixel beyond.
  CHECK(k.contains(S(-0.5), S(-0.5)));
  CHECK(k.contains(S(639.5), S(479.5)));
  CHECK_FALSE(k.contains(S(639.6), S(100)));
  CHECK_FALSE(k.contains(S(100), S(-0.6)));
  CHECK(k.contains(S(15.5), S(15.5), S(16)));
  CHECK_FALSE(k.contains(S(15.4), S(100), S(16)));
  CHECK_FALSE(k.contains(std::numeric_limits<S>::quiet_NaN(), S(100)));
  CHECK(k.template cast<double>().fx == 800.0);
}

TEMPLATE_TEST_CASE("intrinsics: validate names the bad parameter", "[geometry][intrinsics]", float, double) {
  using S = TestType;
  PinholeIntrinsics<S> k;
  k.fx = S(0);
  CHECK_THROWS_WITH(k.validate(), Catch::Contains("fx must be positive"));
  k = {};
  k.cy = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(k.validate(), InvalidArgument);
  k = {};
  k.width = 0;
  CHECK_THROWS_WITH(k.validate(), Catch::Contains("width"));
}
