#pragma once
/// \file
/// One position-controlled rotary joint, the building block of heads put together from
/// different devices (docs/architecture.md, "Modules": the adapters): the paper's head (section 2.1, Fig. 1) has a
/// tilt and two vergence joints, which on a lab's robot are often a pan-tilt unit's tilt axis
/// and two servos.

#include <chrono>

#include "activesense/core/time.hpp"
#include "activesense/hw/status.hpp"

namespace activesense::hw {

/// A joint's reading at one instant.
struct JointReading {
  double angle_rad = 0.0;
  bool moving = false;
  core::Stamp stamp;
};

/// A rotary joint in the device's own angle (radians; the head maps it to its joint angles).
/// prepare() connects and reads the device's parameters, and may be called again after a fault;
/// several joints may share one device (a pan-tilt unit, a servo bus), which each joint then
/// prepares once. Not thread-safe.
class Joint {
 public:
  Joint() = default;
  Joint(const Joint&) = delete;
  Joint& operator=(const Joint&) = delete;
  virtual ~Joint() = default;

  virtual DeviceStatus prepare() = 0;
  /// Enables (holding torque) or relaxes the joint; devices without that return ok.
  virtual DeviceStatus set_enabled(bool enabled) = 0;
  /// Starts a motion to `angle_rad` at `speed_rad_s` (0: the device's default speed) and
  /// returns; outside [min_rad(), max_rad()] or non-finite: invalid_argument, nothing sent.
  virtual DeviceStatus command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds timeout) = 0;
  virtual DeviceStatus read(JointReading& reading, std::chrono::nanoseconds timeout) = 0;

  /// The device's limits, valid after prepare().
  virtual double min_rad() const = 0;
  virtual double max_rad() const = 0;
};

}  // namespace activesense::hw
