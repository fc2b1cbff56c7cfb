#include "activesense/dynamixel/servo_gripper.hpp"

#include <cmath>
#include <limits>

namespace activesense::dynamixel {

hw::DeviceStatus ServoGripper::on_configure() {
  hw::DeviceStatus status = jaw_.prepare();
  if (status == hw::DeviceStatus::ok) status = lift_.prepare();
  if (status != hw::DeviceStatus::ok) return status;
  for (const double rad : {settings_.jaw_open_rad, settings_.jaw_closed_rad}) {
    if (!(rad >= jaw_.min_rad() && rad <= jaw_.max_rad())) return hw::DeviceStatus::invalid_argument;
  }
  for (const double rad : {settings_.lift_up_rad, settings_.lift_down_rad}) {
    if (!(rad >= lift_.min_rad() && rad <= lift_.max_rad())) return hw::DeviceStatus::invalid_argument;
  }
  if (!(settings_.closing_current_ma > 0) || !(settings_.holding_current_ma > 0)) return hw::DeviceStatus::invalid_argument;
  // Operating mode is an EEPROM item: writable only with torque off.
  status = jaw_.set_enabled(false);
  if (status == hw::DeviceStatus::ok) {
    status = bus_.write_value(settings_.jaw_id, xseries::operating_mode.address, xseries::operating_mode.bytes,
                              xseries::mode_current_based_position);
  }
  if (status == hw::DeviceStatus::ok) {
    const auto units = static_cast<std::uint32_t>(std::lround(settings_.closing_current_ma / settings_.units.current_ma_per_unit));
    status = bus_.write_value(settings_.jaw_id, xseries::goal_current.address, xseries::goal_current.bytes, units);
  }
  return status;
}

hw::DeviceStatus ServoGripper::on_activate() {
  hw::DeviceStatus status = jaw_.set_enabled(true);
  if (status == hw::DeviceStatus::ok) status = lift_.set_enabled(true);
  return status;
}

hw::DeviceStatus ServoGripper::on_deactivate() {
  const hw::DeviceStatus jaw = jaw_.set_enabled(false);
  const hw::DeviceStatus lift = lift_.set_enabled(false);
  return jaw != hw::DeviceStatus::ok ? jaw : lift;
}

hw::DeviceStatus ServoGripper::move(ServoJoint& joint, double goal_rad, bool& flag, bool flag_value,
                                    std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  const hw::DeviceStatus status = joint.command(goal_rad, 0.0, timeout);
  if (status == hw::DeviceStatus::ok) flag = flag_value;
  return status;
}

hw::DeviceStatus ServoGripper::open(std::chrono::nanoseconds timeout) {
  return move(jaw_, settings_.jaw_open_rad, closing_, false, timeout);
}
hw::DeviceStatus ServoGripper::close(std::chrono::nanoseconds timeout) {
  return move(jaw_, settings_.jaw_closed_rad, closing_, true, timeout);
}
hw::DeviceStatus ServoGripper::lift(std::chrono::nanoseconds timeout) {
  return move(lift_, settings_.lift_up_rad, lifting_, true, timeout);
}
hw::DeviceStatus ServoGripper::lower(std::chrono::nanoseconds timeout) {
  return move(lift_, settings_.lift_down_rad, lifting_, false, timeout);
}

hw::DeviceStatus ServoGripper::read_state(hw::GripperState& state, hw::ReadingTime when,
                                          std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  return hw::read_on_request(when, timeout, reading_tolerance, [&](std::chrono::nanoseconds) {
    ServoFeedback jaw, lift;
    hw::DeviceStatus status = read_feedback(bus_, settings_.jaw_id, jaw);
    if (status == hw::DeviceStatus::ok) status = read_feedback(bus_, settings_.lift_id, lift);
    if (status != hw::DeviceStatus::ok) return status;
    const auto& units = settings_.units;
    const double jaw_rad = units.to_rad(jaw.position);
    const double lift_rad = units.to_rad(lift.position);
    const double current_ma = std::fabs(double(jaw.current) * units.current_ma_per_unit);
    const bool jaw_at_closed = std::fabs(jaw_rad - settings_.jaw_closed_rad) <= settings_.position_tolerance_rad;
    state.closed = closing_;
    state.holding = closing_ && !jaw.moving && !jaw_at_closed && current_ma >= settings_.holding_current_ma;
    state.lifted = lifting_ && std::fabs(lift_rad - settings_.lift_up_rad) <= settings_.position_tolerance_rad;
    // A jaw stalled on the object no longer moves: that motion is over too.
    state.busy = (jaw.moving && !state.holding) || lift.moving;
    state.grip_position_m = std::numeric_limits<double>::quiet_NaN();
    state.stamp = core::Stamp::from_steady(std::chrono::steady_clock::now());
    return hw::DeviceStatus::ok;
  });
}

}  // namespace activesense::dynamixel
