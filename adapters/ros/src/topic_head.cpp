#include "activesense/ros/topic_head.hpp"

#include <algorithm>
#include <cmath>

#include "activesense/ros/joint_motion.hpp"

namespace activesense::ros {

TopicHead::TopicHead(geometry::StereoHead<double> geometry, JointStateListener& joints, JointCommander& commander,
                     HeadJointNames names)
    : geometry_(std::move(geometry)), joints_(joints), commander_(commander), names_(std::move(names)) {
  commander_.require_joints(names_.all());
}

hw::DeviceStatus TopicHead::command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                                    std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!goal_allowed(goal) || !std::isfinite(speeds.tilt_rad_s) || !std::isfinite(speeds.vergence_rad_s) ||
      speeds.tilt_rad_s < 0.0 || speeds.vergence_rad_s < 0.0) {
    return hw::DeviceStatus::invalid_argument;
  }
  double duration_s = 0.0;
  hw::HeadState now;
  if (read_state(now, hw::ReadingTime::latest(), timeout) == hw::DeviceStatus::ok) {
    duration_s = std::max({motion_duration_s(now.joints.tilt_rad, goal.tilt_rad, speeds.tilt_rad_s),
                           motion_duration_s(now.joints.vergence_left_rad, goal.vergence_left_rad, speeds.vergence_rad_s),
                           motion_duration_s(now.joints.vergence_right_rad, goal.vergence_right_rad,
                                             speeds.vergence_rad_s)});
  }
  const hw::DeviceStatus status =
      commander_.send(names_.all(), {goal.tilt_rad, goal.vergence_left_rad, goal.vergence_right_rad}, duration_s);
  if (status == hw::DeviceStatus::ok) goal_ = goal;
  return status;
}

hw::DeviceStatus TopicHead::read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  std::vector<JointSample> samples;
  const hw::DeviceStatus status = joints_.read(names_.all(), samples, when, timeout);
  if (status != hw::DeviceStatus::ok) return status;
  state.joints = {samples[0].position, samples[1].position, samples[2].position};
  const std::vector<double> goal =
      goal_ ? std::vector<double>{goal_->tilt_rad, goal_->vergence_left_rad, goal_->vergence_right_rad}
            : std::vector<double>{};
  state.moving = joints_moving(samples, goal, moving_rad_s, goal_tolerance_rad);
  state.stamp = std::max({samples[0].stamp, samples[1].stamp, samples[2].stamp});
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::ros
