#include "activesense/geometry/projection.hpp"

#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "activesense/geometry/stereo_head.hpp"
#include "support/numeric_jacobian.hpp"

using activesense::core::deg_to_rad;
using activesense::geometry::HeadJointState;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::project;
using activesense::geometry::ProjectionStatus;
using activesense::geometry::StereoHead;
using activesense::test::numeric_jacobian;
using activesense::test::relative_error;

TEST_CASE("projection: analytic Jacobian equals central differences", "[geometry][projection]") {
  // Strong tilt and vergence, non-ideal mounts, different intrinsics per camera.
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.03, -0.01, 0.02);
  mount.linear() = (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY())).toRotationMatrix();
  const StereoHead<double> head(0.28, {}, mount, Eigen::Isometry3d::Identity());
  const PinholeIntrinsics<double> kl{1200, 1210, 300, 250, 640, 480};
  const PinholeIntrinsics<double> kr{640, 645, 330, 235, 640, 480};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> tilt(deg_to_rad(-60.0), deg_to_rad(60.0));
  std::uniform_real_distribution<double> verge(deg_to_rad(-45.0), deg_to_rad(45.0));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 2000 && checked < 500; ++trial) {
    const HeadJointState<double> q{tilt(rng), verge(rng), verge(rng)};
    const auto cameras = head.cameras(q, kl, kr);
    // A point in front of both cameras: along the left optical axis, perturbed.
    const Eigen::Vector3d point = cameras.left.head_from_camera * Eigen::Vector3d(0.4 * unit(rng), 0.3 * unit(rng), 2.0 + 1.5 * unit(rng));
    const auto p = project(cameras, point);
    if (!p.ok()) continue;
    const auto f = [&](const Eigen::Vector3d& x) { return project(cameras, x).pixels; };
    const Eigen::Matrix<double, 4, 3> numeric = numeric_jacobian<4, 3>(f, point);
    REQUIRE(relative_error(p.jacobian, numeric) < 1e-6);
    ++checked;
  }
  CHECK(checked == 500);
}

TEMPLATE_TEST_CASE("projection: a point on the optical axis lands on the principal point", "[geometry][projection]",
                   float, double) {
  using S = TestType;
  using V = Eigen::Matrix<S, 3, 1>;
  activesense::geometry::CameraView<S> camera;
  camera.intrinsics = {S(800), S(800), S(320), S(240), 640, 480};
  auto p = project(camera, V(0, 0, S(3)));
  REQUIRE(p.ok());
  CHECK(p.pixel.x() == Approx(S(320)));
  CHECK(p.pixel.y() == Approx(S(240)));
  CHECK(p.depth == Approx(S(3)));
  p = project(camera, V(S(0.1), S(-0.2), S(2)));
  CHECK(p.pixel.x() == Approx(S(360)));
  CHECK(p.pixel.y() == Approx(S(160)));
}

TEMPLATE_TEST_CASE("projection: behind the camera and non-finite input are statuses", "[geometry][projection]",
                   float, double) {
  using S = TestType;
  using V = Eigen::Matrix<S, 3, 1>;
  const StereoHead<S> head(S(0.3));
  const PinholeIntrinsics<S> k;
  const auto cameras = head.cameras({}, k, k);
  CHECK(project(cameras, V(S(-1), 0, 0)).status == ProjectionStatus::behind_camera);
  CHECK(project(cameras.left, V(0, S(0.15), 0)).status == ProjectionStatus::behind_camera);
  CHECK(project(cameras, V(std::numeric_limits<S>::quiet_NaN(), 0, 0)).status == ProjectionStatus::not_finite);
  auto bad = cameras;
  bad.right.intrinsics.fx = std::numeric_limits<S>::infinity();
  CHECK(project(bad, V(S(2), 0, 0)).status == ProjectionStatus::not_finite);
}
