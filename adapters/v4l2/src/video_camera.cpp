#include "activesense/v4l2/video_camera.hpp"

#include <sys/stat.h>

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace activesense::v4l2 {

hw::DeviceStatus VideoCamera::on_configure() {
  streams_.clear();
  capture_.release();
  sequence_ = 0;
  struct stat info {};
  if (::stat(settings_.device.c_str(), &info) != 0 || !S_ISCHR(info.st_mode)) {
    last_error_ = settings_.device + ": no V4L2 device (no such character device)";
    return hw::DeviceStatus::fault;
  }
  // Pairs of (property, value) for VideoCapture::open.
  std::vector<int> parameters;
  const auto request = [&](int property, int value) {
    parameters.push_back(property);
    parameters.push_back(value);
  };
  if (settings_.width > 0) request(cv::CAP_PROP_FRAME_WIDTH, settings_.width);
  if (settings_.height > 0) request(cv::CAP_PROP_FRAME_HEIGHT, settings_.height);
  if (settings_.fourcc.size() == 4) {
    const std::string& f = settings_.fourcc;
    request(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]));
  }
  if (!capture_.open(settings_.device, cv::CAP_V4L2, parameters) || !capture_.isOpened()) {
    last_error_ = settings_.device + ": cannot be opened as a V4L2 capture device";
    return hw::DeviceStatus::fault;
  }
  if (settings_.frames_per_s > 0) capture_.set(cv::CAP_PROP_FPS, settings_.frames_per_s);
  streams_.assign(1, capture_);  // shares the device with capture_, for waitAny
  ready_.reserve(1);
  size_ = {int(capture_.get(cv::CAP_PROP_FRAME_WIDTH)), int(capture_.get(cv::CAP_PROP_FRAME_HEIGHT))};
  last_error_.clear();
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus VideoCamera::on_deactivate() {
  streams_.clear();
  capture_.release();
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus VideoCamera::grab(hw::Frame& frame, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!capture_.isOpened() && configure() != hw::DeviceStatus::ok) return hw::DeviceStatus::fault;
  try {
    if (!cv::VideoCapture::waitAny(streams_, ready_,
                                   std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count()) ||
        ready_.empty()) {
      return hw::DeviceStatus::timeout;
    }
  } catch (const cv::Exception& e) {
    last_error_ = settings_.device + ": waiting for a frame failed: " + e.msg;
    return hw::DeviceStatus::fault;
  }
  if (!capture_.retrieve(raw_) || raw_.empty()) {
    last_error_ = settings_.device + ": the driver delivered no image";
    return hw::DeviceStatus::fault;
  }
  const auto now = std::chrono::steady_clock::now();
  const double driver_ms = capture_.get(cv::CAP_PROP_POS_MSEC);
  frame.stamp = driver_ms > 0 && std::isfinite(driver_ms) ? core::Stamp(std::llround(driver_ms * 1e6))
                                                          : core::Stamp::from_steady(now);
  if (settings_.grey && raw_.channels() == 3) {
    cv::cvtColor(raw_, frame.image, cv::COLOR_BGR2GRAY);
  } else {
    raw_.copyTo(frame.image);
  }
  frame.sequence = sequence_++;
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::v4l2
