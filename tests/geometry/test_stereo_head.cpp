#include "activesense/geometry/stereo_head.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"

using activesense::core::deg_to_rad;
using activesense::core::InvalidArgument;
using activesense::geometry::FixationStatus;
using activesense::geometry::HeadJointLimits;
using activesense::geometry::HeadJointState;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::project;
using activesense::geometry::Side;
using activesense::geometry::StereoHead;

TEMPLATE_TEST_CASE("stereo head: frames follow REP 103 at zero joint angles", "[geometry][stereo_head]", float,
                   double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const StereoHead<S> head(S(0.3));
  const HeadJointState<S> zero;
  const auto left = head.head_from_camera(Side::left, zero);
  const auto right = head.head_from_camera(Side::right, zero);
  CHECK(left.translation().isApprox(Vec3(0, S(0.15), 0)));
  CHECK(right.translation().isApprox(Vec3(0, S(-0.15), 0)));
  // Optical z looks along head x; optical x points right (-y); optical y points down (-z).
  CHECK(left.linear().col(2).isApprox(Vec3::UnitX()));
  CHECK(left.linear().col(0).isApprox(-Vec3::UnitY()));
  CHECK(left.linear().col(1).isApprox(-Vec3::UnitZ()));
  // Positive tilt looks down.
  HeadJointState<S> down;
  down.tilt_rad = deg_to_rad(S(30));
  CHECK(head.head_from_camera(Side::left, down).linear().col(2).z() < S(0));
  // Positive vergence turns toward the left (+y).
  HeadJointState<S> turned;
  turned.vergence_left_rad = deg_to_rad(S(10));
  CHECK(head.head_from_camera(Side::left, turned).linear().col(2).y() > S(0));
}

TEMPLATE_TEST_CASE("stereo head: fixation puts the point at both principal points", "[geometry][stereo_head]",
                   float, double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const StereoHead<S> head(S(0.25));
  const PinholeIntrinsics<S> k{S(900), S(900), S(331.25), S(228.5), 640, 480};
  const S tolerance = std::is_same_v<S, float> ? S(2e-2) : S(1e-8);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(0.5, 6.0), y(-1.5, 1.5), z(-1.5, 0.8);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 point(S(x(rng)), S(y(rng)), S(z(rng)));
    const auto fixation = head.fixate(point);
    REQUIRE(fixation.status != FixationStatus::not_finite);
    const auto cameras = head.cameras(fixation.joints, k, k);
    const auto p = project(cameras, point);
    REQUIRE(p.ok());
    REQUIRE(p.pixels(0) == Approx(k.cx).margin(tolerance));
    REQUIRE(p.pixels(1) == Approx(k.cy).margin(tolerance));
    REQUIRE(p.pixels(2) == Approx(k.cx).margin(tolerance));
    REQUIRE(p.pixels(3) == Approx(k.cy).margin(tolerance));
    // Converging on a point between the cameras' lines of sight: left turns right, right turns left.
    if (std::abs(point.y()) < S(0.1)) {
      REQUIRE(fixation.joints.vergence_left_rad < S(0));
      REQUIRE(fixation.joints.vergence_right_rad > S(0));
    }
  }
}

TEMPLATE_TEST_CASE("stereo head: fixation with calibrated mounts", "[geometry][stereo_head]", float, double) {
  using S = TestType;
  using Iso = Eigen::Transform<S, 3, Eigen::Isometry>;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  // Each camera sits 2 cm ahead of its vergence axis and is yawed by a degree on it: the
  // vergences can absorb both, so the fixation is still exact.
  Iso mount_left = Iso::Identity(), mount_right = Iso::Identity();
  mount_left.translation() = Vec3(S(0.02), 0, 0);
  mount_left.linear() = Eigen::AngleAxis<S>(deg_to_rad(S(1)), Vec3::UnitZ()).toRotationMatrix();
  mount_right.translation() = Vec3(S(0.02), 0, 0);
  mount_right.linear() = Eigen::AngleAxis<S>(deg_to_rad(S(-0.7)), Vec3::UnitZ()).toRotationMatrix();
  const StereoHead<S> head(S(0.3), {}, mount_left, mount_right);
  const PinholeIntrinsics<S> k{S(800), S(800), S(320), S(240), 640, 480};
  const Vec3 point(S(2.5), S(0.4), S(-0.6));
  const auto fixation = head.fixate(point);
  REQUIRE(fixation.ok());
  const auto p = project(head.cameras(fixation.joints, k, k), point);
  const S tolerance = std::is_same_v<S, float> ? S(2e-2) : S(1e-7);
  CHECK(p.pixels(0) == Approx(S(320)).margin(tolerance));
  CHECK(p.pixels(1) == Approx(S(240)).margin(tolerance));
  CHECK(p.pixels(2) == Approx(S(320)).margin(tolerance));
  CHECK(p.pixels(3) == Approx(S(240)).margin(tolerance));
}

TEMPLATE_TEST_CASE("stereo head: limits and bad input", "[geometry][stereo_head]", float, double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const StereoHead<S> head(S(0.3));
  // Straight below the head: a tilt of 90 degrees, beyond the default 60.
  CHECK(head.fixate(Vec3(S(0.01), 0, S(-2))).status == FixationStatus::outside_limits);
  CHECK(head.fixate(Vec3(std::numeric_limits<S>::quiet_NaN(), 0, 0)).status == FixationStatus::not_finite);
  CHECK(head.fixate(Vec3(0, S(0.5), 0)).status == FixationStatus::not_in_front);
  CHECK_THROWS_WITH(StereoHead<S>(S(0)), Catch::Contains("baseline_m"));
  HeadJointLimits<S> inverted;
  inverted.tilt_min_rad = S(1);
  inverted.tilt_max_rad = S(0);
  CHECK_THROWS_AS(StereoHead<S>(S(0.3), inverted), InvalidArgument);
  HeadJointLimits<S> limits;
  HeadJointState<S> q;
  CHECK(limits.contains(q));
  q.vergence_right_rad = deg_to_rad(S(50));
  CHECK_FALSE(limits.contains(q));
}
