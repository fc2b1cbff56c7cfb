#pragma once
/// \file
/// The names a stereo-head robot speaks ROS with: its cameras' topics, the joint states, the
/// command topics of the head, the lenses and the gripper, the base's topics, and the joint
/// names. The node, the sim bridge, the bag recorder and the bag replay all read them from one
/// RobotTopics, so that what one publishes the others find (docs/ros.md lists the defaults).

#include <string>

#include "activesense/ros/joint_topics.hpp"
#include "activesense/ros/topic_base.hpp"
#include "activesense/ros/topic_camera.hpp"
#include "activesense/ros/topic_gripper.hpp"
#include "activesense/ros/topic_head.hpp"
#include "activesense/ros/topic_lens.hpp"

namespace activesense::ros {

/// Every topic and joint name of the robot, relative to the node's namespace unless global.
struct RobotTopics {
  CameraTopics left_camera{"stereo/left/image_raw", "stereo/left/camera_info", ImageTransport::raw};
  CameraTopics right_camera{"stereo/right/image_raw", "stereo/right/camera_info", ImageTransport::raw};
  std::string joint_states = "joint_states";
  JointCommandTopics head_commands{JointCommandMode::trajectory, "head_controller/command", {}};
  JointCommandTopics lens_commands{JointCommandMode::trajectory, "zoom_controller/command", {}};
  JointCommandTopics gripper_commands{JointCommandMode::trajectory, "gripper_controller/command", {}};
  BaseTopics base;
  HeadJointNames head_joints;
  std::string zoom_left_joint = "zoom_left";
  std::string zoom_right_joint = "zoom_right";
  GripperJoints gripper;
};

}  // namespace activesense::ros
