#include "activesense/ptu/ptu_joint.hpp"

#include <cmath>
#include <cstdlib>

namespace activesense::ptu {

hw::DeviceStatus PtuJoint::prepare() {
  has_goal_ = false;
  speed_rad_s_ = -1.0;
  return unit_.initialized() ? hw::DeviceStatus::ok : unit_.initialize();
}

hw::DeviceStatus PtuJoint::command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds) {
  if (!unit_.initialized()) return hw::DeviceStatus::not_active;
  if (!std::isfinite(angle_rad) || !std::isfinite(speed_rad_s) || speed_rad_s < 0 || angle_rad < min_rad() ||
      angle_rad > max_rad()) {
    return hw::DeviceStatus::invalid_argument;
  }
  if (speed_rad_s > 0 && speed_rad_s != speed_rad_s_) {
    const hw::DeviceStatus status = unit_.set_speed_rad_s(axis_, speed_rad_s);
    if (status != hw::DeviceStatus::ok) return status;
    speed_rad_s_ = speed_rad_s;
  }
  const long steps = std::lround(angle_rad / unit_.axis(axis_).resolution_rad);
  const hw::DeviceStatus status = unit_.set_position(axis_, steps);
  if (status == hw::DeviceStatus::ok) {
    goal_steps_ = steps;
    has_goal_ = true;
  }
  return status;
}

hw::DeviceStatus PtuJoint::read(hw::JointReading& reading, std::chrono::nanoseconds) {
  if (!unit_.initialized()) return hw::DeviceStatus::not_active;
  long steps = 0;
  const hw::DeviceStatus status = unit_.position(axis_, steps);
  if (status != hw::DeviceStatus::ok) return status;
  reading.angle_rad = double(steps) * unit_.axis(axis_).resolution_rad;
  reading.moving = has_goal_ && std::labs(steps - goal_steps_) > settled_steps_;
  reading.stamp = core::Stamp::from_steady(std::chrono::steady_clock::now());
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::ptu
