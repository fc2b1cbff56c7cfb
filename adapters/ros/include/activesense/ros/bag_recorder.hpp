#pragma once
/// \file
/// Recording the project's own runs as ROS 1 bags on the robot's topics (RobotTopics), so that
/// BagCamera, BagHead and BagLens (or rosbag play and any ROS tool) replay them: per stereo
/// frame both images (sensor_msgs/Image, lossless), both CameraInfo with the intrinsics in force,
/// and one sensor_msgs/JointState with the head's joints and both zoom positions, all with the
/// frame's stamp; the base's odometry as nav_msgs/Odometry. Bag times are the stamps (at least
/// 1 ns: ROS 1 has no bag time 0), so the bag's order is the stamp order.

#include <filesystem>
#include <memory>
#include <string>

#include "activesense/hw/base.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/ros/robot_topics.hpp"

namespace activesense::ros {

/// Writes one bag. Not thread-safe.
class BagRecorder {
 public:
  /// Creates (overwrites) `file`; throws core::ParseError when it cannot be written.
  BagRecorder(const std::filesystem::path& file, RobotTopics topics = {}, std::string frame_prefix = "");
  ~BagRecorder();
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;

  /// Throws core::ParseError when writing fails, core::InvalidArgument for a negative stamp.
  void write(const hw::StereoFrame& frame);
  void write(const hw::Odometry& odometry);
  /// Writes the index; the destructor does it too.
  void close();

  std::size_t frames() const { return frames_; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t frames_ = 0;
};

}  // namespace activesense::ros
