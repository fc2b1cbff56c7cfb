#include "activesense/ros/topic_robot.hpp"

#include <stdexcept>
#include <string>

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

}  // namespace activesense::ros
