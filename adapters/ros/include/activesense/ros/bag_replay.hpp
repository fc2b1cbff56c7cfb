#pragma once
/// \file
/// Replaying ROS 1 bags (rosbag, format 2.0) through the hw/ interfaces, read directly with
/// librosbag (no master, no rosbag play): cameras from sensor_msgs/Image or CompressedImage with
/// their CameraInfo, the head and the lenses from sensor_msgs/JointState. Topics are matched with
/// or without their leading slash. Each camera delivers its topic's messages in the bag's order
/// (the recording time, which is the stamp order of a bag written by BagRecorder); the head and
/// the lenses answer a hw::ReadingTime from the bag's joint states as the topic devices do
/// (joint_samples(): at a frame's stamp, the joint state that held then; latest(), the bag's
/// last), and a lens with a camera the CameraInfo in force then. A bag cannot grow: a stamp after
/// its last joint state is not_yet at once. Commands are accepted and counted, not executed.
/// Malformed bags (unreadable, truncated, unindexed), topics that are missing or carry another
/// message type, and cameras without camera_info are core::ParseError naming the file and the
/// reason.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/ros/joint_topics.hpp"
#include "activesense/ros/stamped_history.hpp"
#include "activesense/ros/topic_camera.hpp"
#include "activesense/ros/topic_head.hpp"

namespace activesense::ros {

/// An open bag, shared by the replay devices of its topics.
class BagReader {
 public:
  /// Opens and indexes the bag; throws core::ParseError(file, 0, reason).
  explicit BagReader(const std::filesystem::path& file);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::filesystem::path& file() const { return file_; }
  /// Every topic (global form) with its message type and count.
  struct TopicInfo {
    std::string type;
    std::size_t messages = 0;
  };
  const std::map<std::string, TopicInfo>& topics() const { return topics_; }
  /// The topic as named in the bag (with or without a slash), or none.
  std::optional<std::string> find(const std::string& topic) const;
  /// Throws core::ParseError unless `topic` is in the bag with one of `types`; returns its
  /// name as in the bag.
  std::string require(const std::string& topic, const std::vector<std::string>& types) const;

  class Impl;
  Impl& impl() { return *impl_; }

 private:
  std::filesystem::path file_;
  std::unique_ptr<Impl> impl_;
  std::map<std::string, TopicInfo> topics_;
  std::map<std::string, std::string> names_in_bag_;  // global name -> name in the bag
};

/// A camera in a bag: its image topic (the type, raw or compressed, is the bag's) and its
/// camera_info topic.
class BagCamera final : public hw::Camera {
 public:
  /// Throws core::ParseError for a missing image or camera_info topic, another type on either,
  /// or a camera_info topic without a valid message.
  BagCamera(BagReader& bag, const CameraTopics& topics);
  ~BagCamera() override;

  /// end_of_stream after the last message; invalid_reading for one that cannot be read or
  /// decoded (last_error() says which and why). Frames carry header.stamp.
  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;

  /// The camera_info in force at `stamp` (the last at or before it; the first before any): K
  /// and the image size, and D.
  const geometry::PinholeIntrinsics<double>& intrinsics(core::Stamp stamp) const;
  const geometry::PlumbBobDistortion<double>& distortion(core::Stamp stamp) const;
  ImageTransport transport() const { return transport_; }
  std::size_t messages() const { return messages_; }
  const std::string& last_error() const { return last_error_; }

 private:
  class Cursor;
  BagReader& bag_;
  ImageTransport transport_ = ImageTransport::raw;
  StampedHistory<geometry::PinholeIntrinsics<double>> calibration_;
  StampedHistory<geometry::PlumbBobDistortion<double>> distortion_;
  std::unique_ptr<Cursor> cursor_;
  std::size_t messages_ = 0;
  std::uint64_t sequence_ = 0;
  std::string last_error_;
};

/// The joints of a JointState topic in a bag, by name.
class BagJointStates {
 public:
  /// Throws core::ParseError for a missing topic, another type, or a joint never named.
  BagJointStates(BagReader& bag, const std::string& topic, const std::vector<std::string>& joints);
  /// The joints' samples at `when`, in the order given (joint_samples()).
  hw::DeviceStatus read(const std::vector<std::string>& joints, hw::ReadingTime when,
                        std::vector<JointSample>& samples) const;

 private:
  JointHistories joints_;
};

/// The head as recorded: joint angles at the stamp asked; goals are checked and counted.
class BagHead final : public hw::Head {
 public:
  BagHead(BagReader& bag, geometry::StereoHead<double> geometry, const std::string& joint_states,
          HeadJointNames names = {});
  const geometry::StereoHead<double>& geometry() const override { return geometry_; }
  hw::DeviceStatus command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                           std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;
  std::size_t commands() const { return commands_; }

 private:
  geometry::StereoHead<double> geometry_;
  HeadJointNames names_;
  BagJointStates joints_;
  std::size_t commands_ = 0;
};

/// A lens as recorded: its motor position (a joint) at the stamp asked and, with a camera, the
/// intrinsics and distortion of that camera's camera_info in force then (otherwise the
/// calibration's).
class BagLens final : public hw::Lens {
 public:
  BagLens(BagReader& bag, geometry::ZoomLensModel<double> calibration, const std::string& joint_states,
          std::string joint, const BagCamera* camera = nullptr);
  const geometry::ZoomLensModel<double>& calibration() const override { return calibration_; }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;
  std::size_t commands() const { return commands_; }

 private:
  geometry::ZoomLensModel<double> calibration_;
  std::string joint_;
  BagJointStates joints_;
  const BagCamera* camera_;
  std::size_t commands_ = 0;
};

}  // namespace activesense::ros
