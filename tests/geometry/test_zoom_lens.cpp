#include "activesense/geometry/zoom_lens.hpp"

#include <limits>
#include <vector>

#include <catch2/catch.hpp>

using activesense::core::InvalidArgument;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::ZoomCalibrationPoint;
using activesense::geometry::ZoomLensModel;

TEMPLATE_TEST_CASE("zoom lens: a parametric 10x lens", "[geometry][zoom_lens]", float, double) {
  using S = TestType;
  const PinholeIntrinsics<S> wide{S(500), S(500), S(319.5), S(239.5), 640, 480};
  const auto lens = ZoomLensModel<S>::parametric(wide, S(10));
  CHECK(lens.min_position() == S(0));
  CHECK(lens.max_position() == S(1000));
  CHECK(lens.min_focal_px() == Approx(S(500)));
  CHECK(lens.max_focal_px() == Approx(S(5000)));
  CHECK(lens.intrinsics(S(0)).fx == Approx(S(500)));
  CHECK(lens.intrinsics(S(1000)).fy == Approx(S(5000)));
  CHECK(lens.intrinsics(S(500)).fx == Approx(S(500) * std::sqrt(S(10))).epsilon(1e-3));
  CHECK(lens.intrinsics(S(500)).cx == Approx(S(319.5)));
  CHECK(lens.intrinsics(S(500)).width == 640);
  CHECK(lens.sigma_px(S(300)) == Approx(S(0.5)));
  // Clamped outside the range.
  CHECK(lens.intrinsics(S(-100)).fx == Approx(S(500)));
  CHECK(lens.clamp_position(S(1200)) == S(1000));
  // The inverse is exact.
  for (int p = 0; p <= 1000; p += 37) {
    const S f = lens.intrinsics(S(p)).fx;
    REQUIRE(lens.focal_to_position(f) == Approx(S(p)).margin(std::is_same_v<S, float> ? 0.05 : 1e-7));
  }
}

TEMPLATE_TEST_CASE("zoom lens: a measured table with a moving principal point", "[geometry][zoom_lens]", float,
                   double) {
  using S = TestType;
  const std::vector<ZoomCalibrationPoint<S>> table{
      {S(0), S(480), S(482), S(318), S(241), S(0.4)},
      {S(4000), S(960), S(965), S(322), S(236), S(0.5)},
      {S(12000), S(2900), S(2910), S(330), S(230), S(0.7)},
      {S(16384), S(4800), S(4815), S(334), S(226), S(0.9)},
  };
  const ZoomLensModel<S> lens(table, 640, 480);
  CHECK(lens.intrinsics(S(4000)).cx == Approx(S(322)));
  CHECK(lens.intrinsics(S(12000)).cy == Approx(S(230)));
  CHECK(lens.sigma_px(S(16384)) == Approx(S(0.9)));
  S previous = S(0);
  for (int p = 0; p <= 16384; p += 64) {
    const S fx = lens.intrinsics(S(p)).fx;
    REQUIRE(fx > previous);
    previous = fx;
    const S cx = lens.intrinsics(S(p)).cx;
    REQUIRE(cx >= S(318));
    REQUIRE(cx <= S(334));
  }
  CHECK(lens.focal_to_position(S(960)) == Approx(S(4000)).margin(0.5));
}

TEMPLATE_TEST_CASE("zoom lens: bad tables are rejected", "[geometry][zoom_lens]", float, double) {
  using S = TestType;
  const std::vector<ZoomCalibrationPoint<S>> decreasing{{S(0), S(900), S(900), S(320), S(240)},
                                                        {S(10), S(800), S(800), S(320), S(240)}};
  CHECK_THROWS_WITH((ZoomLensModel<S>(decreasing, 640, 480)), Catch::Contains("must increase strictly"));
  const std::vector<ZoomCalibrationPoint<S>> one{{S(0), S(900), S(900), S(320), S(240)}};
  CHECK_THROWS_AS((ZoomLensModel<S>(one, 640, 480)), InvalidArgument);
  const std::vector<ZoomCalibrationPoint<S>> negative{{S(0), S(-1), S(900), S(320), S(240)},
                                                      {S(10), S(800), S(800), S(320), S(240)}};
  CHECK_THROWS_AS((ZoomLensModel<S>(negative, 640, 480)), InvalidArgument);
  const std::vector<ZoomCalibrationPoint<S>> ok{{S(0), S(500), S(500), S(320), S(240)},
                                                {S(10), S(800), S(800), S(320), S(240)}};
  CHECK_THROWS_AS((ZoomLensModel<S>(ok, 0, 480)), InvalidArgument);
  // A large image: the size check computes no width * height (it overflowed int; the UBSan build
  // reports that).
  CHECK((ZoomLensModel<S>(ok, 100000, 100000)).width() == 100000);
  const PinholeIntrinsics<S> wide;
  CHECK_THROWS_WITH(ZoomLensModel<S>::parametric(wide, S(0.5)), Catch::Contains("zoom_ratio"));
}

TEST_CASE("zoom lens: the distortion is interpolated between rows without overshoot, clamped outside",
          "[geometry][zoom_lens]") {
  std::vector<ZoomCalibrationPoint<double>> table{{0, 500, 500, 320, 240, 0.5},
                                                  {200, 900, 900, 320, 240, 0.5},
                                                  {500, 2000, 2000, 320, 240, 0.5},
                                                  {1000, 5000, 5000, 320, 240, 0.5}};
  table[0].distortion = {-0.30, 0.10, 0.001, 0.0, 0.0};
  table[1].distortion = {-0.12, 0.03, 0.0, 0.0, 0.0};
  table[2].distortion = {-0.10, 0.01, 0.0, 0.0, 0.0};
  const ZoomLensModel<double> lens(table, 640, 480);
  for (std::size_t i = 0; i < table.size(); ++i) {
    CHECK(lens.distortion(table[i].motor_position).coefficients() == table[i].distortion.coefficients());
  }
  for (double p = 0.0; p <= 1000.0; p += 10.0) {
    const double k1 = lens.distortion(p).k1;
    CHECK(k1 >= -0.30);
    CHECK(k1 <= 0.0);
  }
  CHECK(lens.distortion(-50.0).k1 == -0.30);
  CHECK(lens.distortion(2000.0).is_zero());
  table[3].distortion.k2 = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(ZoomLensModel<double>(table, 640, 480), InvalidArgument);
}
