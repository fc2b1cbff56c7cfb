#pragma once
/// \file
/// A camera: the source of the images the trackers and the classifier read (section 2.1).

#include <chrono>
#include <cstdint>

#include <opencv2/core.hpp>

#include "activesense/core/time.hpp"
#include "activesense/hw/device.hpp"

namespace activesense::hw {

/// One image with its acquisition stamp. `image` is 8-bit (grey or BGR) as the device gives it;
/// `sequence` counts the device's frames and reveals dropped ones.
struct Frame {
  cv::Mat image;
  core::Stamp stamp;
  std::uint64_t sequence = 0;
};

/// A camera. grab() blocks until the next frame or the timeout and fills `frame` only on ok.
class Camera : public Device {
 public:
  virtual DeviceStatus grab(Frame& frame, std::chrono::nanoseconds timeout) = 0;
};

}  // namespace activesense::hw
