#pragma once
/// \file
/// A holonomic mobile base (section 3.1): velocity commands in the base frame (REP 103: x
/// forward, y left, yaw counter-clockwise), relative motions, odometry, and a stop that always
/// works.

#include <chrono>
#include <cmath>

#include "activesense/core/time.hpp"
#include "activesense/hw/device.hpp"
#include "activesense/hw/reading_time.hpp"

namespace activesense::hw {

/// A planar pose or displacement: x, y in metres, yaw in radians.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  bool all_finite() const { return std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(yaw_rad); }
};

/// A base velocity in the base frame.
struct BaseVelocity {
  double vx_m_s = 0.0;
  double vy_m_s = 0.0;
  double omega_rad_s = 0.0;

  bool all_finite() const { return std::isfinite(vx_m_s) && std::isfinite(vy_m_s) && std::isfinite(omega_rad_s); }
};

/// Odometry: the base's pose in its odometry frame, its velocity, and whether it moves.
struct Odometry {
  Pose2 pose;
  BaseVelocity velocity;
  bool moving = false;  ///< the velocity (as the device knows it) is not zero
  core::Stamp stamp;
};

/// A holonomic base. A velocity command holds until the next command or stop(); motions by a
/// displacement are closed on the odometry by the caller (task::RelativeMove), not by the device.
/// stop() must succeed whatever state the device is in.
class Base : public Device {
 public:
  virtual DeviceStatus command_velocity(const BaseVelocity& velocity, std::chrono::nanoseconds timeout) = 0;
  /// The odometry at `when` (the ReadingTime contract, hw/reading_time.hpp): ok with the pose
  /// that held then, its `stamp` when it was taken; too_old, not_yet, or the device's failure.
  virtual DeviceStatus read_odometry(Odometry& odometry, ReadingTime when, std::chrono::nanoseconds timeout) = 0;
  /// Stops all motion now; safe to call in any state, from error paths, and repeatedly.
  virtual DeviceStatus stop() noexcept = 0;
};

}  // namespace activesense::hw
