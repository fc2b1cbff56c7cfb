#pragma once
/// \file
/// The paper's stereo head (section 2.1, Fig. 1): a shared tilt axis and one vergence axis per
/// camera, position-controlled, with speeds and limits; the pan axis is unused.

#include <chrono>

#include "activesense/core/time.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/hw/device.hpp"
#include "activesense/hw/reading_time.hpp"

namespace activesense::hw {

/// The head's joints at one instant, as the encoders read them.
struct HeadState {
  geometry::HeadJointState<double> joints;
  bool moving = false;
  core::Stamp stamp;
};

/// Joint speeds for a position command, rad/s; zero means the device's default speed.
struct HeadSpeeds {
  double tilt_rad_s = 0.0;
  double vergence_rad_s = 0.0;
};

/// A tilt + two-vergence head. command() returns once the device accepted the goal; goals
/// outside limits() or non-finite return invalid_argument and nothing moves.
class Head : public Device {
 public:
  /// The head's kinematics (baseline, mounts, limits) as calibrated.
  virtual const geometry::StereoHead<double>& geometry() const = 0;

  virtual DeviceStatus command(const geometry::HeadJointState<double>& goal, const HeadSpeeds& speeds,
                               std::chrono::nanoseconds timeout) = 0;
  /// The joints at `when` (the ReadingTime contract, hw/reading_time.hpp): ok with the state
  /// that held then, its `stamp` when it was taken; too_old, not_yet, or the device's failure.
  virtual DeviceStatus read_state(HeadState& state, ReadingTime when, std::chrono::nanoseconds timeout) = 0;

  const geometry::HeadJointLimits<double>& limits() const { return geometry().limits(); }

 protected:
  /// For adapters: whether a goal may be sent.
  bool goal_allowed(const geometry::HeadJointState<double>& goal) const {
    return goal.all_finite() && limits().contains(goal);
  }
};

}  // namespace activesense::hw
