#pragma once
/// \file
/// A whole robot on ROS topics (RobotTopics): the stereo cameras, the joint-state listener and
/// the command topics, the head, both lenses, the base and the gripper, built, brought up, and
/// the StereoRig over them; what activesense_node drives the task with, on a real robot or on
/// activesense_sim_bridge.

#include <chrono>
#include <limits>
#include <memory>
#include <string>

#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/ros/robot_topics.hpp"

namespace activesense::ros {

/// What a robot on topics is made of besides its topic names: the head's and lenses'
/// calibrations and the stereo pairing. Plain value type.
struct TopicRobotConfiguration {
  TopicRobotConfiguration(geometry::ZoomLensModel<double> left, geometry::ZoomLensModel<double> right)
      : left_lens(std::move(left)), right_lens(std::move(right)) {}

  RobotTopics topics;
  geometry::StereoHead<double> head{0.30};
  geometry::ZoomLensModel<double> left_lens, right_lens;
  double lens_speed_per_s = std::numeric_limits<double>::infinity();  ///< the zoom motors' top speed, units/s
  std::chrono::nanoseconds stereo_slop = std::chrono::milliseconds(5);  ///< two images within it are one stereo frame
  std::size_t camera_queue = 1;                                         ///< images kept per camera
};

/// The robot's devices, configured and activated at construction (throws std::runtime_error
/// naming the device that cannot be brought up). Non-copyable; not thread-safe (each device
/// serves its own callback queue in its calls).
class TopicRobot {
 public:
  TopicRobot(const ::ros::NodeHandle& node, const TopicRobotConfiguration& configuration);
  ~TopicRobot();
  TopicRobot(const TopicRobot&) = delete;
  TopicRobot& operator=(const TopicRobot&) = delete;

  hw::StereoRig& rig() { return *rig_; }
  /// Waits until the robot delivers what a frame of the task needs: a stereo pair with the
  /// head's and lenses' readings at its stamp (StereoRig::grab) and the base's odometry at that
  /// stamp. Retries within `timeout` (a node started before its drivers, topics connected in any
  /// order, the first joint state after the first images); ok, or the last attempt's failure
  /// with the device that gave it in `failure`. The frame it grabbed is dropped.
  hw::DeviceStatus wait_until_delivering(std::chrono::nanoseconds timeout, std::string& failure);
  TopicBase& base() { return *base_; }
  TopicGripper& gripper() { return *gripper_; }
  const RobotTopics& topics() const { return topics_; }

 private:
  RobotTopics topics_;
  std::unique_ptr<StereoTopicCameras> cameras_;
  std::unique_ptr<JointStateListener> joints_;
  std::unique_ptr<JointCommander> head_commander_, lens_commander_, gripper_commander_;
  std::unique_ptr<TopicHead> head_;
  std::unique_ptr<TopicLens> left_lens_, right_lens_;
  std::unique_ptr<TopicBase> base_;
  std::unique_ptr<TopicGripper> gripper_;
  std::unique_ptr<hw::StereoRig> rig_;
};

}  // namespace activesense::ros
