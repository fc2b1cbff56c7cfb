// The gaze goal fixates the target in both cameras, within the joint limits.
#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/task/gaze_controller.hpp"

namespace as = activesense;

TEST_CASE("gaze: the goal puts the target on both optical axes") {
  const as::geometry::StereoHead<double> head(0.3);
  const as::task::GazeController gaze(head);
  const as::geometry::PinholeIntrinsics<double> k{900, 900, 319.5, 239.5, 640, 480};
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(2.0, 0.3, -0.2), Eigen::Vector3d(0.8, -0.4, 0.3),
                                       Eigen::Vector3d(5.0, 0.0, -0.8)}) {
    const auto goal = gaze.goal(target);
    REQUIRE(goal);
    const auto cameras = head.cameras(*goal, k, k);
    for (const auto& camera : {cameras.left, cameras.right}) {
      const auto p = as::geometry::project(camera, target);
      REQUIRE(p.ok());
      CHECK((p.pixel - Eigen::Vector2d(k.cx, k.cy)).norm() < 1e-6);
    }
  }
}

TEST_CASE("gaze: goals beyond the limits are clamped to them and no goal behind the head or for NaN") {
  as::geometry::HeadJointLimits<double> limits;
  limits.tilt_max_rad = as::core::deg_to_rad(10.0);
  const as::geometry::StereoHead<double> head(0.3, limits);
  const as::task::GazeController gaze(head);
  const auto low = gaze.goal({1.0, 0.0, -1.0});  // 45 degrees down
  REQUIRE(low);
  CHECK(low->tilt_rad == limits.tilt_max_rad);
  const auto side = gaze.goal({0.2, 2.0, 0.0});  // far to the left: both vergences past 45 degrees
  REQUIRE(side);
  CHECK(side->vergence_left_rad == limits.vergence_max_rad);
  CHECK(side->vergence_right_rad == limits.vergence_max_rad);
  CHECK_FALSE(gaze.goal({0.0, 0.0, 0.0}));
  CHECK_FALSE(gaze.goal({std::nan(""), 0.0, 1.0}));
}
