// The head's motion from odometry is exact: a point fixed in the world keeps its place.
#include <catch2/catch.hpp>

#include "activesense/task/ego_motion.hpp"

namespace as = activesense;

namespace {

// A world point in the head frame of a base at `pose` with the head at `head_in_base`.
Eigen::Vector3d in_head(const as::hw::Pose2& pose, const Eigen::Vector3d& head_in_base, const Eigen::Vector3d& world) {
  return as::task::planar_transform(pose).inverse() * world - head_in_base;
}

}  // namespace

TEST_CASE("ego motion: a world point maps from the old head frame to the new one") {
  const Eigen::Vector3d head_in_base(0.1, -0.02, 0.8), world(2.0, 0.7, 0.3);
  const as::hw::Pose2 before{0.3, -0.2, 0.4}, after{0.9, 0.1, -0.3};
  const Eigen::Isometry3d motion = as::task::head_motion(before, after, head_in_base);
  const Eigen::Vector3d expected = in_head(after, head_in_base, world);
  CHECK((motion * in_head(before, head_in_base, world) - expected).norm() < 1e-12);
  // The rotation is the base's turn, about z.
  CHECK(Eigen::AngleAxisd(motion.linear()).angle() == Approx(0.7));
}

TEST_CASE("ego motion: standing still is the identity and two steps compose") {
  const Eigen::Vector3d head(0.1, 0.0, 0.8);
  const as::hw::Pose2 a{1.0, 2.0, 0.5}, b{1.2, 2.1, 0.6}, c{1.1, 2.4, 0.2};
  CHECK(as::task::head_motion(a, a, head).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const Eigen::Isometry3d two = as::task::head_motion(b, c, head) * as::task::head_motion(a, b, head);
  CHECK(two.isApprox(as::task::head_motion(a, c, head), 1e-12));
}
