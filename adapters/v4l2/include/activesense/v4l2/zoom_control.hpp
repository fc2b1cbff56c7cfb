#pragma once
/// \file
/// A camera's absolute zoom control (V4L2_CID_ZOOM_ABSOLUTE, the UVC "Zoom (Absolute)" of
/// zoom webcams and USB block cameras), behind an interface so that the lens logic is tested
/// against a fake.

#include <cstdint>
#include <string>

#include "activesense/hw/status.hpp"

namespace activesense::v4l2 {

/// The control's range as the driver reports it, in the device's own zoom units.
struct ZoomRange {
  std::int32_t minimum = 0, maximum = 0, step = 1;
};

/// A zoom control. open() fails with `fault` when the device is missing and `unsupported` when
/// it has no absolute zoom. Not thread-safe.
class ZoomControl {
 public:
  ZoomControl() = default;
  ZoomControl(const ZoomControl&) = delete;
  ZoomControl& operator=(const ZoomControl&) = delete;
  virtual ~ZoomControl() = default;

  virtual hw::DeviceStatus open(ZoomRange& range) = 0;
  virtual void close() = 0;
  virtual hw::DeviceStatus set(std::int32_t value) = 0;
  /// The value the driver reports; on most UVC cameras the lens' current position, on some the
  /// last value set.
  virtual hw::DeviceStatus get(std::int32_t& value) = 0;
  virtual const std::string& last_error() const = 0;
};

/// The control on a V4L2 device node (/dev/videoN), through VIDIOC_QUERYCTRL, VIDIOC_G_CTRL and
/// VIDIOC_S_CTRL.
class V4l2ZoomControl final : public ZoomControl {
 public:
  explicit V4l2ZoomControl(std::string device) : device_(std::move(device)) {}
  ~V4l2ZoomControl() override { close(); }

  hw::DeviceStatus open(ZoomRange& range) override;
  void close() override;
  hw::DeviceStatus set(std::int32_t value) override;
  hw::DeviceStatus get(std::int32_t& value) override;
  const std::string& last_error() const override { return last_error_; }

 private:
  std::string device_;
  int fd_ = -1;
  std::string last_error_;
};

}  // namespace activesense::v4l2
