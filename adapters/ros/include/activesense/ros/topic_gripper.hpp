#pragma once
/// \file
/// The lift gripper (section 3, Fig. 7) on ROS topics: a jaw joint (its opening, e.g. metres)
/// and a lift joint in sensor_msgs/JointState, commanded through a JointCommander. Holding is
/// read as a servo gripper shows it: the jaw, commanded closed, has stopped (its velocity; a jaw
/// stalled on the object never reaches its goal, so the jaw's velocity must be published) with
/// an effort of at least holding_effort (a gripper that publishes no effort never reports
/// holding).

#include <optional>
#include <string>

#include "activesense/hw/gripper.hpp"
#include "activesense/ros/joint_topics.hpp"

namespace activesense::ros {

/// The gripper's joints and their positions.
struct GripperJoints {
  std::string jaw = "gripper_jaw";
  std::string lift = "gripper_lift";
  double jaw_open = 0.10;
  double jaw_closed = 0.0;
  double lift_up = 0.10;
  double lift_down = 0.0;
  double tolerance = 0.005;     ///< joint units
  double holding_effort = 1.0;  ///< the jaw's effort units (N, A, ...)
  double moving = 1e-3;         ///< joint units per second
};

/// A gripper whose joints are on ROS topics. The listener and the commander must outlive it.
class TopicGripper final : public hw::Gripper {
 public:
  /// Throws core::InvalidArgument when the commander cannot command the joints.
  TopicGripper(JointStateListener& joints, JointCommander& commander, GripperJoints configuration = {});

  hw::DeviceStatus open(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus close(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lift(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lower(std::chrono::nanoseconds timeout) override;
  /// The jaw and lift joints at `when` from the listener (as TopicHead::read_state).
  /// grip_position_m is NaN: the joints do not tell how far the object is inside.
  hw::DeviceStatus read_state(hw::GripperState& state, hw::ReadingTime when,
                              std::chrono::nanoseconds timeout) override;

 private:
  hw::DeviceStatus send(const std::string& joint, double position, std::optional<double>& goal);
  JointStateListener& joints_;
  JointCommander& commander_;
  GripperJoints configuration_;
  std::optional<double> jaw_goal_, lift_goal_;
};

}  // namespace activesense::ros
