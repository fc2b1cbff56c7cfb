#pragma once
/// \file
/// The paper's stereo head (section 2.1: a shared tilt, one vergence axis per camera) on ROS
/// topics: joint angles from sensor_msgs/JointState, goals through a JointCommander
/// (JointTrajectory or one Float64 per joint).

#include <optional>
#include <string>
#include <vector>

#include "activesense/hw/head.hpp"
#include "activesense/ros/joint_topics.hpp"

namespace activesense::ros {

/// The head's joint names in the robot's JointState messages and commands.
struct HeadJointNames {
  std::string tilt = "head_tilt";
  std::string vergence_left = "head_vergence_left";
  std::string vergence_right = "head_vergence_right";

  std::vector<std::string> all() const { return {tilt, vergence_left, vergence_right}; }
};

/// A head whose joints are on ROS topics. The head is moving while a joint's velocity exceeds
/// moving_rad_s or, for publishers that leave velocities out, while a joint is farther than
/// goal_tolerance_rad from the last goal. A trajectory goal's duration is the longest joint
/// motion at the commanded speeds (0 for the device's default speed). The listener and the
/// commander must outlive the head.
class TopicHead final : public hw::Head {
 public:
  /// Throws core::InvalidArgument when the commander cannot command these joints.
  TopicHead(geometry::StereoHead<double> geometry, JointStateListener& joints, JointCommander& commander,
            HeadJointNames names = {});

  const geometry::StereoHead<double>& geometry() const override { return geometry_; }
  hw::DeviceStatus command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                           std::chrono::nanoseconds timeout) override;
  /// The joints at `when` from the listener (JointStateListener::read: latest(), timeout until
  /// every joint has been heard once; at(s), interpolated at s, not_yet until each has a sample
  /// at or after s, too_old before the samples kept).
  hw::DeviceStatus read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

  double moving_rad_s = 1e-3;
  double goal_tolerance_rad = 1e-3;

 private:
  geometry::StereoHead<double> geometry_;
  JointStateListener& joints_;
  JointCommander& commander_;
  HeadJointNames names_;
  std::optional<geometry::HeadJointState<double>> goal_;
};

}  // namespace activesense::ros
