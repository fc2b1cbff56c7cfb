#include "activesense/geometry/stereo_cameras.hpp"

#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"

using activesense::core::InvalidArgument;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::Side;
using activesense::geometry::stereo_from_calibration;

TEMPLATE_TEST_CASE("stereo cameras from an OpenCV calibration (X_r = R X_l + T)", "[geometry][stereo_cameras]",
                   float, double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const Eigen::Matrix<S, 3, 3> r = Eigen::AngleAxis<S>(S(0.05), Vec3(S(0.1), S(1), S(0)).normalized()).toRotationMatrix();
  const Vec3 t(S(-0.12), S(0.002), S(0.001));
  const PinholeIntrinsics<S> kl{S(800), S(800), S(320), S(240), 640, 480};
  const PinholeIntrinsics<S> kr{S(810), S(805), S(322), S(238), 640, 480};
  const auto cameras = stereo_from_calibration(r, t, kl, kr);
  CHECK(cameras.left.head_from_camera.matrix().isIdentity());
  CHECK(cameras[Side::right].intrinsics.fx == S(810));
  // The head frame is the left camera's frame; a point there maps into the right frame by R, T.
  const Vec3 x_left(S(0.3), S(-0.2), S(2.5));
  const Vec3 x_right = cameras.right.head_from_camera.inverse(Eigen::Isometry) * x_left;
  CHECK((x_right - (r * x_left + t)).norm() < S(1e-5));
  CHECK((cameras.right.centre() - (-r.transpose() * t)).norm() < S(1e-6));
}

TEMPLATE_TEST_CASE("stereo cameras: bad calibrations are rejected", "[geometry][stereo_cameras]", float, double) {
  using S = TestType;
  const PinholeIntrinsics<S> k;
  const Eigen::Matrix<S, 3, 1> t(S(-0.1), 0, 0);
  Eigen::Matrix<S, 3, 3> scaled = Eigen::Matrix<S, 3, 3>::Identity() * S(1.1);
  CHECK_THROWS_WITH(stereo_from_calibration(scaled, t, k, k), Catch::Contains("proper rotation"));
  Eigen::Matrix<S, 3, 3> reflection = Eigen::Matrix<S, 3, 3>::Identity();
  reflection(2, 2) = S(-1);
  CHECK_THROWS_AS(stereo_from_calibration(reflection, t, k, k), InvalidArgument);
  Eigen::Matrix<S, 3, 1> nan_t = t;
  nan_t(1) = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(stereo_from_calibration(Eigen::Matrix<S, 3, 3>::Identity().eval(), nan_t, k, k), InvalidArgument);
  PinholeIntrinsics<S> bad = k;
  bad.fx = S(-1);
  CHECK_THROWS_AS(stereo_from_calibration(Eigen::Matrix<S, 3, 3>::Identity().eval(), t, k, bad), InvalidArgument);
}
