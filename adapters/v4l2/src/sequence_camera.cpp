#include "activesense/v4l2/sequence_camera.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace activesense::v4l2 {

std::vector<std::string> image_files(const std::string& source) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code error;
  if (fs::is_directory(source, error)) {
    for (const auto& entry : fs::directory_iterator(source, error)) {
      std::string extension = entry.path().extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      for (const char* known : {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"}) {
        if (extension == known && entry.is_regular_file()) files.push_back(entry.path().string());
      }
    }
    std::sort(files.begin(), files.end());
  } else if (source.find_first_of("*?") != std::string::npos) {
    std::vector<cv::String> found;
    try {
      cv::glob(source, found, false);
    } catch (const cv::Exception&) {
      found.clear();
    }
    files.assign(found.begin(), found.end());
    std::sort(files.begin(), files.end());
  }
  return files;
}

hw::DeviceStatus SequenceCamera::on_configure() {
  video_.release();
  next_ = 0;
  if (!(settings_.frames_per_s > 0) || !std::isfinite(settings_.frames_per_s)) {
    last_error_ = "frames_per_s must be positive";
    return hw::DeviceStatus::invalid_argument;
  }
  files_ = image_files(settings_.source);
  if (!files_.empty()) {
    count_ = files_.size();
    return hw::DeviceStatus::ok;
  }
  if (std::filesystem::is_directory(settings_.source) || settings_.source.find_first_of("*?") != std::string::npos) {
    last_error_ = settings_.source + ": no image files";
    return hw::DeviceStatus::fault;
  }
  if (!std::filesystem::is_regular_file(settings_.source) || !video_.open(settings_.source, cv::CAP_FFMPEG) || !video_.isOpened()) {
    last_error_ = settings_.source + ": neither a folder of images, a glob nor a readable video file";
    return hw::DeviceStatus::fault;
  }
  const double frames = video_.get(cv::CAP_PROP_FRAME_COUNT);
  count_ = frames > 0 && std::isfinite(frames) ? std::size_t(frames) : 0;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus SequenceCamera::grab(hw::Frame& frame, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  const std::size_t index = next_;
  double stamp_s = double(index) / settings_.frames_per_s;
  if (!files_.empty()) {
    if (index >= files_.size()) return hw::DeviceStatus::end_of_stream;
    ++next_;
    raw_ = cv::imread(files_[index], settings_.grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (raw_.empty()) {
      last_error_ = files_[index] + ": cannot be decoded";
      return hw::DeviceStatus::invalid_reading;
    }
  } else {
    if (!video_.read(raw_) || raw_.empty()) return hw::DeviceStatus::end_of_stream;
    ++next_;
    const double ms = video_.get(cv::CAP_PROP_POS_MSEC);
    if (ms >= 0 && std::isfinite(ms)) stamp_s = ms * 1e-3;
    if (settings_.grey && raw_.channels() == 3) cv::cvtColor(raw_, raw_, cv::COLOR_BGR2GRAY);
  }
  raw_.copyTo(frame.image);
  frame.stamp = core::Stamp::from_seconds(stamp_s);
  frame.sequence = index;
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::v4l2
