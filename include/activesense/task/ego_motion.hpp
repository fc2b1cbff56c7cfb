#pragma once
/// \file
/// The head's motion from the base's odometry (section 2.1: the robot's own motion is taken out
/// of the target's estimate before each update, estimation::apply_ego_motion).

#include <Eigen/Geometry>

#include "activesense/hw/base.hpp"

namespace activesense::task {

/// A planar pose as a rigid transform of 3-D space (rotation about z).
inline Eigen::Isometry3d planar_transform(const hw::Pose2& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  t.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

/// The head's rigid motion while the base moved from odometry pose `before` to `after`, as
/// new_head_from_old: a point p fixed in the world, p_old in the old head frame, is
/// new_head_from_old * p_old in the new one. The head sits on the base at `head_in_base_m`,
/// unrotated (its tilt and vergences are in the cameras, not in the head frame).
inline Eigen::Isometry3d head_motion(const hw::Pose2& before, const hw::Pose2& after,
                                     const Eigen::Vector3d& head_in_base_m) {
  Eigen::Isometry3d base_from_head = Eigen::Isometry3d::Identity();
  base_from_head.translation() = head_in_base_m;
  return base_from_head.inverse() * planar_transform(after).inverse() * planar_transform(before) * base_from_head;
}

}  // namespace activesense::task
