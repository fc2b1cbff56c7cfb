#include "activesense/v4l2/zoom_lens.hpp"

#include <cmath>

namespace activesense::v4l2 {

hw::DeviceStatus ZoomLens::on_configure() {
  has_command_ = false;
  const hw::DeviceStatus status = control_.open(range_);
  if (status != hw::DeviceStatus::ok) return status;
  if (calibration_.min_position() < range_.minimum || calibration_.max_position() > range_.maximum) {
    return hw::DeviceStatus::invalid_argument;
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus ZoomLens::command_position(double position, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!position_in_range(position)) return hw::DeviceStatus::invalid_argument;
  const double steps = std::round((position - range_.minimum) / range_.step);
  const auto value = static_cast<std::int32_t>(range_.minimum + steps * range_.step);
  const hw::DeviceStatus status = control_.set(value);
  if (status == hw::DeviceStatus::ok) {
    commanded_ = value;
    has_command_ = true;
    commanded_at_ = std::chrono::steady_clock::now();
  }
  return status;
}

hw::DeviceStatus ZoomLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  return hw::read_on_request(when, timeout, reading_tolerance, [&](std::chrono::nanoseconds) {
    std::int32_t value = 0;
    const hw::DeviceStatus status = control_.get(value);
    if (status != hw::DeviceStatus::ok) return status;
    if (value < range_.minimum || value > range_.maximum) return hw::DeviceStatus::invalid_reading;
    const auto now = std::chrono::steady_clock::now();
    state.position = calibration_.clamp_position(double(value));
    state.intrinsics = calibration_.intrinsics(state.position);
    state.distortion = calibration_.distortion(state.position);
    state.moving = has_command_ && (value != commanded_ || now - commanded_at_ < settle_time_);
    state.stamp = core::Stamp::from_steady(now);
    return hw::DeviceStatus::ok;
  });
}

}  // namespace activesense::v4l2
