#pragma once
/// \file
/// A motorised zoom lens driven through a camera's absolute zoom control (section 2.1: the
/// zoom planner's actions are motor positions), calibrated by a geometry::ZoomLensModel whose
/// motor positions are the device's zoom units (examples/calibrate_zoom measures it).

#include <chrono>
#include <limits>

#include "activesense/hw/lens.hpp"
#include "activesense/hw/on_request.hpp"
#include "activesense/v4l2/zoom_control.hpp"

namespace activesense::v4l2 {

/// The lens. configure() opens the control and checks that the calibrated positions lie in the
/// device's range (invalid_argument otherwise). Commands are rounded to the control's step. The
/// lens counts as moving while the control reports a value other than the last command, and
/// for `settle_time` after a command (for drivers that report the goal at once). The control is
/// read on request: read_state() answers ReadingTime::at(s) by hw::read_on_request on the steady
/// clock, within reading_tolerance. The control must outlive the lens.
class ZoomLens final : public hw::Lens {
 public:
  ZoomLens(ZoomControl& control, geometry::ZoomLensModel<double> calibration,
           std::chrono::milliseconds settle_time = std::chrono::milliseconds(0))
      : control_(control), calibration_(std::move(calibration)), settle_time_(settle_time) {}

  const geometry::ZoomLensModel<double>& calibration() const override { return calibration_; }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

  double max_speed() const override { return max_speed_per_s; }

  const ZoomRange& range() const { return range_; }
  /// The zoom motor's top speed (motor units per second, from the lens's data sheet or measured
  /// with head_bringup); infinity leaves the zoom planner's reach unlimited.
  double max_speed_per_s = std::numeric_limits<double>::infinity();
  /// How far in the past a stamp may lie for read_state() to answer it with the control's
  /// current value (hw::read_on_request).
  std::chrono::nanoseconds reading_tolerance = hw::on_request_tolerance;

 protected:
  hw::DeviceStatus on_configure() override;

 private:
  ZoomControl& control_;
  geometry::ZoomLensModel<double> calibration_;
  std::chrono::milliseconds settle_time_;
  ZoomRange range_;
  std::int32_t commanded_ = 0;
  bool has_command_ = false;
  std::chrono::steady_clock::time_point commanded_at_;
};

}  // namespace activesense::v4l2
