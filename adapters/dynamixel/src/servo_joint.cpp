#include "activesense/dynamixel/servo_joint.hpp"

#include <cmath>

namespace activesense::dynamixel {

hw::DeviceStatus read_feedback(DynamixelBus& bus, std::uint8_t id, ServoFeedback& feedback) {
  std::vector<std::uint8_t> block;
  const hw::DeviceStatus status =
      bus.read(id, xseries::feedback_block.address, static_cast<std::uint16_t>(xseries::feedback_block.bytes), block);
  if (status != hw::DeviceStatus::ok) return status;
  const auto at = [&](const xseries::Item& item) { return block.data() + (item.address - xseries::feedback_block.address); };
  feedback.moving = *at(xseries::moving) != 0;
  feedback.current = static_cast<std::int16_t>(from_little_endian(at(xseries::present_current), 2));
  feedback.position = static_cast<std::int32_t>(from_little_endian(at(xseries::present_position), 4));
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus ServoJoint::prepare() {
  prepared_ = false;
  speed_rad_s_ = -1.0;
  hw::DeviceStatus status = bus_.is_open() ? hw::DeviceStatus::ok : bus_.open();
  if (status == hw::DeviceStatus::ok) status = bus_.ping(id_, identity_);
  std::uint32_t max_steps = 0, min_steps = 0;
  if (status == hw::DeviceStatus::ok) {
    status = bus_.read_value(id_, xseries::max_position_limit.address, xseries::max_position_limit.bytes, max_steps);
  }
  if (status == hw::DeviceStatus::ok) {
    status = bus_.read_value(id_, xseries::min_position_limit.address, xseries::min_position_limit.bytes, min_steps);
  }
  if (status != hw::DeviceStatus::ok) return status;
  if (!(min_steps < max_steps) || max_steps > 1u << 20) return hw::DeviceStatus::invalid_reading;
  min_rad_ = units_.to_rad(static_cast<std::int32_t>(min_steps));
  max_rad_ = units_.to_rad(static_cast<std::int32_t>(max_steps));
  prepared_ = true;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus ServoJoint::set_enabled(bool enabled) {
  if (!prepared_) return hw::DeviceStatus::not_active;
  return bus_.write_value(id_, xseries::torque_enable.address, xseries::torque_enable.bytes, enabled ? 1 : 0);
}

hw::DeviceStatus ServoJoint::command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds) {
  if (!prepared_) return hw::DeviceStatus::not_active;
  if (!std::isfinite(angle_rad) || !std::isfinite(speed_rad_s) || speed_rad_s < 0 || angle_rad < min_rad_ ||
      angle_rad > max_rad_) {
    return hw::DeviceStatus::invalid_argument;
  }
  if (speed_rad_s > 0 && speed_rad_s != speed_rad_s_) {
    const hw::DeviceStatus status = bus_.write_value(id_, xseries::profile_velocity.address,
                                                     xseries::profile_velocity.bytes, units_.to_velocity_units(speed_rad_s));
    if (status != hw::DeviceStatus::ok) return status;
    speed_rad_s_ = speed_rad_s;
  }
  const auto steps = static_cast<std::int32_t>(std::lround(units_.to_steps(angle_rad)));
  return bus_.write_value(id_, xseries::goal_position.address, xseries::goal_position.bytes,
                          static_cast<std::uint32_t>(steps));
}

hw::DeviceStatus ServoJoint::read(hw::JointReading& reading, std::chrono::nanoseconds) {
  if (!prepared_) return hw::DeviceStatus::not_active;
  ServoFeedback feedback;
  const hw::DeviceStatus status = read_feedback(bus_, id_, feedback);
  if (status != hw::DeviceStatus::ok) return status;
  reading.angle_rad = units_.to_rad(feedback.position);
  reading.moving = feedback.moving;
  reading.stamp = core::Stamp::from_steady(std::chrono::steady_clock::now());
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::dynamixel
