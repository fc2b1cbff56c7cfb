#pragma once
/// \file
/// The paper's lift gripper (section 3, Fig. 7) on two X-series servos: a jaw servo in
/// current-based position mode, so that it closes with a limited force and stalls on the
/// object, and a lift servo in position mode.

#include "activesense/dynamixel/servo_joint.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/on_request.hpp"

namespace activesense::dynamixel {

/// The gripper's servos and positions.
struct ServoGripperSettings {
  std::uint8_t jaw_id = 1;
  std::uint8_t lift_id = 2;
  double jaw_open_rad = 0.8;
  double jaw_closed_rad = -0.2;     ///< past the point where the jaws touch, so that they squeeze
  double lift_up_rad = 0.6;
  double lift_down_rad = 0.0;
  double closing_current_ma = 300;  ///< the jaw's current limit while closing (its grip force)
  double holding_current_ma = 150;  ///< a stalled jaw drawing at least this much holds something
  double position_tolerance_rad = 0.03;  ///< at a goal when this close
  xseries::ServoUnits units;
};

/// The gripper. configure() pings both servos and sets the jaw's current-based position mode
/// and goal current (with torque off, as the EEPROM items require); activate() enables both.
/// `holding` is true when the jaw, commanded closed, has stopped short of its closed position
/// while drawing at least the holding current. grip_position_m is NaN (servos cannot measure
/// how deep the object sits). The servos are read on request: read_state() answers
/// ReadingTime::at(s) by hw::read_on_request on the steady clock, within reading_tolerance. The
/// bus must outlive the gripper.
class ServoGripper final : public hw::Gripper {
 public:
  ServoGripper(DynamixelBus& bus, ServoGripperSettings settings)
      : bus_(bus), settings_(settings), jaw_(bus, settings.jaw_id, settings.units),
        lift_(bus, settings.lift_id, settings.units) {}

  hw::DeviceStatus open(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus close(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lift(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lower(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::GripperState& state, hw::ReadingTime when,
                              std::chrono::nanoseconds timeout) override;

  const ServoGripperSettings& settings() const { return settings_; }
  /// How far in the past a stamp may lie for read_state() to answer it with the servos' current
  /// readings (hw::read_on_request).
  std::chrono::nanoseconds reading_tolerance = hw::on_request_tolerance;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override;
  hw::DeviceStatus on_deactivate() override;

 private:
  /// Sends `joint` to `goal_rad` and, once accepted, sets `flag` to `flag_value`.
  hw::DeviceStatus move(ServoJoint& joint, double goal_rad, bool& flag, bool flag_value,
                        std::chrono::nanoseconds timeout);

  DynamixelBus& bus_;
  ServoGripperSettings settings_;
  ServoJoint jaw_, lift_;
  bool closing_ = false, lifting_ = false;
};

}  // namespace activesense::dynamixel
