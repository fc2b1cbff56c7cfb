#pragma once
/// \file
/// Cameras on ROS topics (section 2.1's cameras, as a robot's camera drivers publish them):
/// sensor_msgs/Image or sensor_msgs/CompressedImage with the sensor_msgs/CameraInfo beside it,
/// decoded through cv_bridge. Frames carry the messages' acquisition stamps (header.stamp).
/// A stereo pair is matched by stamp with message_filters' approximate-time policy within a
/// configurable slop; the two cameras then deliver the matched frames in step, so that a
/// hw::StereoRig (with max_skew >= slop) pairs them as they were matched.
///
/// Threads: each camera (or pair) serves its own callback queue inside grab(); no spinner is
/// needed. Not thread-safe.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>

#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"
#include "activesense/hw/camera.hpp"

namespace activesense::ros {

/// Which message the image topic carries.
enum class ImageTransport {
  raw,         ///< sensor_msgs/Image
  compressed,  ///< sensor_msgs/CompressedImage (JPEG or PNG), e.g. ".../image_raw/compressed"
};

/// One camera's topics.
struct CameraTopics {
  std::string image = "image_raw";
  std::string camera_info = "camera_info";
  ImageTransport transport = ImageTransport::raw;
};

/// The latest CameraInfo a camera heard, as intrinsics and distortion.
struct CameraCalibration {
  geometry::PinholeIntrinsics<double> intrinsics;
  geometry::PlumbBobDistortion<double> distortion;
  core::Stamp stamp;
};

/// One camera. grab() returns the oldest frame not yet delivered (at most `queue_size` are kept;
/// older ones are dropped and counted).
class TopicCamera final : public hw::Camera {
 public:
  TopicCamera(const ::ros::NodeHandle& node, CameraTopics topics, std::size_t queue_size = 2);
  ~TopicCamera() override;

  /// timeout when no frame arrived in time; invalid_reading for an image message that cannot be
  /// decoded (last_error() says why); not_active unless active.
  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;

  /// The latest camera_info heard, if any (malformed ones are ignored and counted in errors()).
  const std::optional<CameraCalibration>& calibration() const { return calibration_; }
  std::size_t dropped() const { return dropped_; }
  std::size_t errors() const { return errors_; }
  const std::string& last_error() const { return last_error_; }

 protected:
  hw::DeviceStatus on_activate() override;
  hw::DeviceStatus on_deactivate() override;

 private:
  struct Subscriptions;
  CameraTopics topics_;
  std::size_t queue_size_;
  ::ros::CallbackQueue queue_;
  ::ros::NodeHandle node_;
  std::unique_ptr<Subscriptions> subscriptions_;
  std::deque<hw::Frame> frames_;
  std::optional<CameraCalibration> calibration_;
  std::uint64_t sequence_ = 0;
  std::size_t dropped_ = 0, errors_ = 0, image_errors_ = 0;
  std::string last_error_;
};

/// A stereo pair matched by stamp. left() and right() are the two cameras; bring up the pair
/// (configure and activate either camera: both follow), then grab left and right in turn.
class StereoTopicCameras {
 public:
  /// `slop`: the largest stamp difference of a matched pair (ApproximateTime's max interval).
  StereoTopicCameras(const ::ros::NodeHandle& node, CameraTopics left, CameraTopics right,
                     std::chrono::nanoseconds slop = std::chrono::milliseconds(5), std::size_t queue_size = 2);
  ~StereoTopicCameras();
  StereoTopicCameras(const StereoTopicCameras&) = delete;
  StereoTopicCameras& operator=(const StereoTopicCameras&) = delete;

  hw::Camera& left();
  hw::Camera& right();

  /// The latest camera_info of each side, if heard.
  const std::optional<CameraCalibration>& left_calibration() const;
  const std::optional<CameraCalibration>& right_calibration() const;

  /// Pairs matched, pairs dropped because the queue was full, messages that could not be decoded.
  std::size_t pairs() const;
  std::size_t dropped() const;
  std::size_t errors() const;
  const std::string& last_error() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace activesense::ros
