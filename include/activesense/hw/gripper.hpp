#pragma once
/// \file
/// A lift-like gripper at the front of the base (section 3, Fig. 7): open, close, lift, lower.

#include <chrono>
#include <cmath>
#include <limits>

#include "activesense/core/time.hpp"
#include "activesense/hw/device.hpp"
#include "activesense/hw/reading_time.hpp"

namespace activesense::hw {

/// The gripper at one instant. `grip_position_m` is how far the held object intrudes into the
/// gripper (the paper's ideal is 80 mm), NaN when the device cannot measure it or holds nothing.
struct GripperState {
  bool closed = false;
  bool lifted = false;
  bool holding = false;
  bool busy = false;  ///< a commanded motion is still running
  double grip_position_m = std::numeric_limits<double>::quiet_NaN();
  core::Stamp stamp;
};

/// A gripper. Each command starts a motion and returns; read_state() reports `busy` until it
/// is done.
class Gripper : public Device {
 public:
  virtual DeviceStatus open(std::chrono::nanoseconds timeout) = 0;
  virtual DeviceStatus close(std::chrono::nanoseconds timeout) = 0;
  virtual DeviceStatus lift(std::chrono::nanoseconds timeout) = 0;
  virtual DeviceStatus lower(std::chrono::nanoseconds timeout) = 0;
  /// The gripper at `when` (the ReadingTime contract, hw/reading_time.hpp): ok with the state
  /// that held then, its `stamp` when it was taken; too_old, not_yet, or the device's failure.
  virtual DeviceStatus read_state(GripperState& state, ReadingTime when, std::chrono::nanoseconds timeout) = 0;
};

}  // namespace activesense::hw
