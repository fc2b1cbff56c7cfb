#pragma once
/// \file
/// A V4L2 camera (a USB zoom camera, a frame grabber) through OpenCV's VideoCapture with the
/// V4L2 backend: size, rate and pixel format requested at configure(), frames grey or BGR,
/// stamped with the driver's buffer time (CLOCK_MONOTONIC on UVC) where it gives one.

#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "activesense/hw/camera.hpp"

namespace activesense::v4l2 {

/// What to ask the device for; zero keeps the driver's choice.
struct VideoCameraSettings {
  std::string device = "/dev/video0";
  int width = 0, height = 0;
  double frames_per_s = 0;
  std::string fourcc;  ///< e.g. "MJPG", "YUYV"; empty: the driver's
  bool grey = true;    ///< deliver 8-bit grey (the trackers' input) instead of BGR
};

/// The camera. configure() opens the device (fault with the reason in last_error() when it is
/// missing or not a capture device); grab() waits for the next frame up to its timeout
/// (VideoCapture::waitAny) and returns timeout when none came.
class VideoCamera final : public hw::Camera {
 public:
  explicit VideoCamera(VideoCameraSettings settings) : settings_(std::move(settings)) {}

  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;
  const std::string& last_error() const { return last_error_; }
  /// The size the driver delivers (after configure()).
  cv::Size size() const { return size_; }

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_deactivate() override;

 private:
  VideoCameraSettings settings_;
  cv::VideoCapture capture_;
  std::vector<cv::VideoCapture> streams_;  // capture_ again, as VideoCapture::waitAny takes it
  std::vector<int> ready_;
  cv::Mat raw_;
  cv::Size size_;
  std::uint64_t sequence_ = 0;
  std::string last_error_;
};

}  // namespace activesense::v4l2
