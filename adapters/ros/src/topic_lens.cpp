#include "activesense/ros/topic_lens.hpp"

#include "activesense/ros/joint_motion.hpp"

namespace activesense::ros {

TopicLens::TopicLens(geometry::ZoomLensModel<double> calibration, JointStateListener& joints,
                     JointCommander& commander, std::string joint)
    : calibration_(std::move(calibration)), joints_(joints), commander_(commander), joint_(std::move(joint)) {
  commander_.require_joints({joint_});
}

hw::DeviceStatus TopicLens::command_position(double position, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!position_in_range(position)) return hw::DeviceStatus::invalid_argument;
  const hw::DeviceStatus status = commander_.send({joint_}, {position});
  if (status == hw::DeviceStatus::ok) goal_ = position;
  return status;
}

hw::DeviceStatus TopicLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  std::vector<JointSample> samples;
  const hw::DeviceStatus status = joints_.read({joint_}, samples, when, timeout);
  if (status != hw::DeviceStatus::ok) return status;
  const double position = samples[0].position;
  const double slack = 1e-9 * (calibration_.max_position() - calibration_.min_position());
  if (position < calibration_.min_position() - slack || position > calibration_.max_position() + slack) {
    return hw::DeviceStatus::invalid_reading;
  }
  state.position = position;
  state.intrinsics = calibration_.intrinsics(calibration_.clamp_position(position));
  state.distortion = calibration_.distortion(calibration_.clamp_position(position));
  state.moving = joints_moving(samples, goal_ ? std::vector<double>{*goal_} : std::vector<double>{}, moving_per_s,
                               goal_tolerance);
  state.stamp = samples[0].stamp;
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::ros
