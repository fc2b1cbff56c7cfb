#pragma once
/// \file
/// A motorised zoom lens (section 2.1): commanded by motor position or focal length, read back
/// with the intrinsics in force, calibrated by a geometry::ZoomLensModel.

#include <chrono>
#include <cmath>
#include <limits>

#include "activesense/core/time.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/device.hpp"
#include "activesense/hw/reading_time.hpp"

namespace activesense::hw {

/// The lens at one instant: its motor position, the intrinsics and distortion it gives (from its
/// calibration, geometry::ZoomLensModel), whether it moves.
struct LensState {
  double position = 0.0;
  geometry::PinholeIntrinsics<double> intrinsics;
  geometry::PlumbBobDistortion<double> distortion;  ///< zeros when the calibration has none
  bool moving = false;
  core::Stamp stamp;
};

/// A zoom lens. Commands return once the device accepted them (they do not wait for the
/// motion); a position outside the calibration range returns invalid_argument.
class Lens : public Device {
 public:
  /// The calibration (motor position <-> intrinsics) of this lens.
  virtual const geometry::ZoomLensModel<double>& calibration() const = 0;

  virtual DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) = 0;
  /// The lens at `when` (the ReadingTime contract, hw/reading_time.hpp): ok with the state that
  /// held then, its `stamp` when it was taken; too_old, not_yet, or the device's failure.
  virtual DeviceStatus read_state(LensState& state, ReadingTime when, std::chrono::nanoseconds timeout) = 0;
  /// The motor's top speed in motor units per second: how far the lens gets before the next
  /// frame (the zoom planner's reach). Infinity when the device does not tell it.
  virtual double max_speed() const { return std::numeric_limits<double>::infinity(); }

  /// Commands the motor position that gives focal length `fx_px` by the calibration.
  DeviceStatus command_focal_length(double fx_px, std::chrono::nanoseconds timeout) {
    const auto& lens = calibration();
    if (!std::isfinite(fx_px) || fx_px < lens.min_focal_px() || fx_px > lens.max_focal_px()) {
      return DeviceStatus::invalid_argument;
    }
    return command_position(lens.focal_to_position(fx_px), timeout);
  }

 protected:
  /// For adapters: whether `position` is a command the calibration covers.
  bool position_in_range(double position) const {
    return std::isfinite(position) && position >= calibration().min_position() &&
           position <= calibration().max_position();
  }
};

}  // namespace activesense::hw
