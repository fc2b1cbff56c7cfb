#include "activesense/ros/topic_robot.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace activesense::ros {

TopicRobot::TopicRobot(const ::ros::NodeHandle& node, const TopicRobotConfiguration& c) : topics_(c.topics) {
  cameras_ = std::make_unique<StereoTopicCameras>(node, topics_.left_camera, topics_.right_camera, c.stereo_slop,
                                                  c.camera_queue);
  joints_ = std::make_unique<JointStateListener>(node, topics_.joint_states);
  head_commander_ = std::make_unique<JointCommander>(node, topics_.head_commands);
  lens_commander_ = std::make_unique<JointCommander>(node, topics_.lens_commands);
  gripper_commander_ = std::make_unique<JointCommander>(node, topics_.gripper_commands);
  head_ = std::make_unique<TopicHead>(c.head, *joints_, *head_commander_, topics_.head_joints);
  left_lens_ = std::make_unique<TopicLens>(c.left_lens, *joints_, *lens_commander_, topics_.zoom_left_joint);
  right_lens_ = std::make_unique<TopicLens>(c.right_lens, *joints_, *lens_commander_, topics_.zoom_right_joint);
  left_lens_->max_speed_per_s = right_lens_->max_speed_per_s = c.lens_speed_per_s;
  base_ = std::make_unique<TopicBase>(node, topics_.base);
  gripper_ = std::make_unique<TopicGripper>(*joints_, *gripper_commander_, topics_.gripper);
  rig_ = std::make_unique<hw::StereoRig>(cameras_->left(), cameras_->right(), *left_lens_, *right_lens_, *head_,
                                         std::max(c.stereo_slop, std::chrono::nanoseconds(1)));
  const std::pair<hw::Device*, const char*> devices[] = {
      {&cameras_->left(), "left camera"}, {&cameras_->right(), "right camera"}, {left_lens_.get(), "left lens"},
      {right_lens_.get(), "right lens"},  {head_.get(), "head"},               {base_.get(), "base"},
      {gripper_.get(), "gripper"}};
  for (const auto& [device, name] : devices) {
    const auto status = hw::bring_up(*device);
    if (status != hw::DeviceStatus::ok) {
      throw std::runtime_error(std::string("bringing up the ") + name + ": " + hw::to_string(status));
    }
  }
}

TopicRobot::~TopicRobot() { base_->stop(); }

hw::DeviceStatus TopicRobot::wait_until_delivering(std::chrono::nanoseconds timeout, std::string& failure) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::max(std::chrono::nanoseconds(std::chrono::milliseconds(1)),
                               std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now()));
    hw::StereoFrame frame;
    hw::DeviceStatus status = rig_->grab(frame, std::min(left, std::chrono::nanoseconds(std::chrono::seconds(1))));
    failure = "camera";
    if (status == hw::DeviceStatus::ok) {
      hw::Odometry odometry;
      status = base_->read_odometry(odometry, hw::ReadingTime::at(frame.stamp), std::chrono::seconds(1));
      failure = "base_odometry";
      if (status == hw::DeviceStatus::ok) {
        failure.clear();
        return status;
      }
    }
    if (std::chrono::steady_clock::now() >= deadline) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace activesense::ros
