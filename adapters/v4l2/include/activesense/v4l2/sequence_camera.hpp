#pragma once
/// \file
/// A recording as a camera: a folder of images (in name order), a glob ("dir/*.png") or a video
/// file (read through OpenCV's FFmpeg backend), delivered frame by frame with stamps at a fixed rate (or the video's own), so that
/// the tracker and the task logic run on a user's recordings (no zoom: pair it with a fixed
/// lens).

#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "activesense/hw/camera.hpp"

namespace activesense::v4l2 {

/// Where the frames come from and how they are stamped.
struct SequenceCameraSettings {
  std::string source;          ///< a folder, a glob, or a video file
  double frames_per_s = 25.0;  ///< stamps of image files: frame i at i / frames_per_s
  bool grey = true;            ///< deliver 8-bit grey instead of BGR
};

/// The image files of a folder (png, jpg, jpeg, pgm, ppm, bmp, tif, tiff; sorted by name) or a
/// glob; empty when there are none.
std::vector<std::string> image_files(const std::string& source);

/// The camera. configure() finds the frames (fault, with the reason in last_error(), when there
/// are none or the video cannot be opened); grab() returns end_of_stream after the last frame
/// and invalid_reading for an image file that cannot be decoded (the sequence goes on after it).
class SequenceCamera final : public hw::Camera {
 public:
  explicit SequenceCamera(SequenceCameraSettings settings) : settings_(std::move(settings)) {}

  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;
  const std::string& last_error() const { return last_error_; }
  /// The number of frames, when known (image files, or the video's frame count).
  std::size_t frame_count() const { return count_; }

 protected:
  hw::DeviceStatus on_configure() override;

 private:
  SequenceCameraSettings settings_;
  std::vector<std::string> files_;
  cv::VideoCapture video_;
  cv::Mat raw_;
  std::size_t next_ = 0, count_ = 0;
  std::string last_error_;
};

}  // namespace activesense::v4l2
