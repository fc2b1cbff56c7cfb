#pragma once
/// \file
/// activesense_node's private parameters (docs/ros.md lists each with its default): the robot
/// on topics and the task's parameters, read from a NodeHandle. A value that cannot be used
/// throws core::InvalidArgument naming the parameter.

#include <ros/node_handle.h>

#include "activesense/ros/topic_robot.hpp"
#include "activesense/task/gripping_task.hpp"

namespace activesense::ros {

/// ~image_transport, ~left_image, ~left_camera_info, ~right_..., ~joint_states,
/// ~<head|lens|gripper>_command_mode / _command_topic / _float64_topics, ~cmd_vel, ~odom, the
/// lenses (~<side>_lens_calibration_file, or a parametric lens: ~image_width_px,
/// ~image_height_px, ~lens_wide_focal_px, ~lens_zoom_ratio, ~lens_max_position, ~lens_sigma_px,
/// required without a file; core::InvalidArgument names a missing one), ~lens_speed_per_s (the
/// zoom planner's reach; unset: unlimited), the head (~head_baseline_m, ~tilt_min_deg, ...), ~stereo_slop_s, ~queue_size.
TopicRobotConfiguration robot_configuration(const ::ros::NodeHandle& private_node);

/// ~head_in_base_{x,y,z}_m, ~object_radius_m, ~classification_distance_m, ~classifier_focal_px,
/// ~grip_surface_x_m, ~zoom_planning, ~fixed_focal_px, ~max_speed_m_s, ~max_omega_deg_s,
/// ~phase_timeout_s, ~measure_pause_s, ~device_timeout_s (1.0).
task::GrippingTaskParameters task_parameters(const ::ros::NodeHandle& private_node);

}  // namespace activesense::ros
