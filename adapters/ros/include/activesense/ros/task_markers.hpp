#pragma once
/// \file
/// The gripping task drawn in rviz (visualization_msgs/MarkerArray, TaskPublisher's ~markers):
/// the tracked target with the ellipsoid of the EKF's position covariance (head frame), and,
/// once the grip direction is planned (section 3.1, Fig. 6), the circle the base drives around
/// the target and the direction it then approaches from (odometry frame).

#include <optional>
#include <string>

#include <Eigen/Core>
#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include "activesense/hw/base.hpp"

namespace activesense::ros {

/// The circle of a planned grip action (task::CircleController): around the tracked point at the
/// base's distance from it, counter-clockwise (seen from above) by minus the action, in the
/// odometry frame.
struct CirclePath {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< the tracked point
  double radius_m = 0.0;                               ///< base centre to the tracked point
  double start_angle_rad = 0.0;                        ///< where the base starts, seen from the centre
  double sweep_rad = 0.0;                              ///< counter-clockwise positive

  /// The base's position after `fraction` (0..1) of the sweep.
  Eigen::Vector2d at(double fraction) const;
};

/// The path the base takes for `action_rad` from `base_in_odom`, the target at `target_in_base`
/// (base frame). Throws core::InvalidArgument for non-finite input or a target on the base's
/// centre.
CirclePath circle_path(const hw::Pose2& base_in_odom, const Eigen::Vector3d& target_in_base, double action_rad);

/// The ellipsoid that holds `probability` of a Gaussian at `mean` with `covariance`: a SPHERE
/// marker whose scale is the axes' full lengths, 2 sqrt(chi2_3(probability) * eigenvalue), turned
/// to the eigenvectors. None for a covariance that is not finite; negative eigenvalues (rounding)
/// count as zero.
std::optional<visualization_msgs::Marker> covariance_ellipsoid(const Eigen::Vector3d& mean,
                                                               const Eigen::Matrix3d& covariance, double probability);

/// Namespace "target": the tracked point (id 0, a 2 cm sphere) and its 95 % ellipsoid (id 1), in
/// `header`'s frame (the head's).
visualization_msgs::MarkerArray target_markers(const Eigen::Vector3d& position, const Eigen::Matrix3d& covariance,
                                               const std_msgs::Header& header);

/// Namespace "grip_plan": the circling path (id 0, a line strip at `height_m` above the
/// odometry frame's ground) and the approach at its end toward the target (id 1, an arrow).
visualization_msgs::MarkerArray grip_plan_markers(const CirclePath& path, const std_msgs::Header& header,
                                                  double height_m = 0.01);

/// One DELETEALL marker: clears what an earlier run drew.
visualization_msgs::MarkerArray clear_markers();

}  // namespace activesense::ros
