#pragma once
/// \file
/// One X-series Dynamixel servo as a hw::Joint: a vergence axis of the paper's head (section
/// 2.1), or its tilt, in position mode.

#include "activesense/dynamixel/bus.hpp"
#include "activesense/dynamixel/control_table.hpp"
#include "activesense/hw/joint.hpp"

namespace activesense::dynamixel {

/// A servo on a bus. prepare() opens the bus if needed, pings the servo and reads its position
/// limits (EEPROM items 48/52), which bound every command. The bus must outlive the joint.
class ServoJoint final : public hw::Joint {
 public:
  ServoJoint(DynamixelBus& bus, std::uint8_t id, xseries::ServoUnits units = {}) : bus_(bus), id_(id), units_(units) {}

  hw::DeviceStatus prepare() override;
  hw::DeviceStatus set_enabled(bool enabled) override;
  hw::DeviceStatus command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read(hw::JointReading& reading, std::chrono::nanoseconds timeout) override;
  double min_rad() const override { return min_rad_; }
  double max_rad() const override { return max_rad_; }

  std::uint8_t id() const { return id_; }
  const PingReply& identity() const { return identity_; }

 private:
  DynamixelBus& bus_;
  std::uint8_t id_;
  xseries::ServoUnits units_;
  PingReply identity_;
  bool prepared_ = false;
  double min_rad_ = 0.0, max_rad_ = 0.0;
  double speed_rad_s_ = -1.0;
};

/// The servo's feedback in one read (items 122 .. 135).
struct ServoFeedback {
  bool moving = false;
  std::int16_t current = 0;   ///< raw units (see ServoUnits::current_ma_per_unit)
  std::int32_t position = 0;  ///< steps
};

/// Reads moving, present current and present position of one servo in one packet.
hw::DeviceStatus read_feedback(DynamixelBus& bus, std::uint8_t id, ServoFeedback& feedback);

}  // namespace activesense::dynamixel
