#include "activesense/ros/topic_gripper.hpp"

#include <cmath>
#include <limits>

#include "activesense/core/check.hpp"
#include "activesense/ros/joint_motion.hpp"

namespace activesense::ros {

TopicGripper::TopicGripper(JointStateListener& joints, JointCommander& commander, GripperJoints configuration)
    : joints_(joints), commander_(commander), configuration_(std::move(configuration)) {
  commander_.require_joints({configuration_.jaw, configuration_.lift});
  core::require_positive("tolerance", configuration_.tolerance);
  core::require_non_negative("holding_effort", configuration_.holding_effort);
}

hw::DeviceStatus TopicGripper::send(const std::string& joint, double position, std::optional<double>& goal) {
  if (!active()) return hw::DeviceStatus::not_active;
  const hw::DeviceStatus status = commander_.send({joint}, {position});
  if (status == hw::DeviceStatus::ok) goal = position;
  return status;
}

hw::DeviceStatus TopicGripper::open(std::chrono::nanoseconds) {
  return send(configuration_.jaw, configuration_.jaw_open, jaw_goal_);
}
hw::DeviceStatus TopicGripper::close(std::chrono::nanoseconds) {
  return send(configuration_.jaw, configuration_.jaw_closed, jaw_goal_);
}
hw::DeviceStatus TopicGripper::lift(std::chrono::nanoseconds) {
  return send(configuration_.lift, configuration_.lift_up, lift_goal_);
}
hw::DeviceStatus TopicGripper::lower(std::chrono::nanoseconds) {
  return send(configuration_.lift, configuration_.lift_down, lift_goal_);
}

hw::DeviceStatus TopicGripper::read_state(hw::GripperState& state, hw::ReadingTime when,
                                          std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  const GripperJoints& c = configuration_;
  std::vector<JointSample> samples;
  const hw::DeviceStatus status = joints_.read({c.jaw, c.lift}, samples, when, timeout);
  if (status != hw::DeviceStatus::ok) return status;
  const JointSample& jaw = samples[0];
  const JointSample& lift = samples[1];
  const auto goal_of = [](const std::optional<double>& goal) {
    return goal ? std::vector<double>{*goal} : std::vector<double>{};
  };
  const bool jaw_moving = joints_moving({jaw}, goal_of(jaw_goal_), c.moving, c.tolerance);
  const bool lift_moving = joints_moving({lift}, goal_of(lift_goal_), c.moving, c.tolerance);
  const bool commanded_closed =
      jaw_goal_ ? *jaw_goal_ == c.jaw_closed : std::abs(jaw.position - c.jaw_closed) <= c.tolerance;
  state.busy = jaw_moving || lift_moving;
  state.closed = commanded_closed && !jaw_moving;
  state.holding = state.closed && std::isfinite(jaw.effort) && std::abs(jaw.effort) >= c.holding_effort;
  state.lifted = std::abs(lift.position - c.lift_up) <= c.tolerance;
  state.grip_position_m = std::numeric_limits<double>::quiet_NaN();
  state.stamp = std::max(jaw.stamp, lift.stamp);
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::ros
