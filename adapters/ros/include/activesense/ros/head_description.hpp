#pragma once
/// \file
/// The stereo head as a URDF (robot_description), so that robot_state_publisher turns the joint
/// states into TF and rviz draws the head: the kinematics of geometry::StereoHead (section 2.1,
/// Fig. 1) link by link. The root is the head frame; the robot's own description (or the
/// task's static base -> head transform) places it on the base.
///
///   activesense_head --head_tilt (revolute, y)--> activesense_tilt_link
///     --head_vergence_left (revolute, z, at +baseline/2 on y)--> left_vergence_link
///       --fixed (the camera's mount)--> left_camera_link (x forward, REP 103)
///         --fixed (rpy -pi/2 0 -pi/2)--> left_camera_optical_frame (z forward, x right, y down)
///     and the same for the right camera at -baseline/2.
///
/// Images are stamped in the optical frames (`*_optical_frame`, REP 103), which TF then places.

#include <array>
#include <string>

#include "activesense/geometry/stereo_head.hpp"
#include "activesense/ros/topic_head.hpp"

namespace activesense::ros {

/// The head's link names, left first. `with_prefix` puts a prefix before each (several robots
/// in one TF tree).
struct HeadLinks {
  std::string head = "activesense_head";
  std::string tilt = "activesense_tilt_link";
  std::array<std::string, 2> vergence{"left_vergence_link", "right_vergence_link"};
  std::array<std::string, 2> camera{"left_camera_link", "right_camera_link"};
  std::array<std::string, 2> optical{"left_camera_optical_frame", "right_camera_optical_frame"};

  HeadLinks with_prefix(const std::string& prefix) const;
};

/// What the URDF needs beyond the kinematics: its name, the joints' names (those of the joint
/// states) and speed limit (URDF requires one for a revolute joint), the links' names.
struct HeadDescriptionOptions {
  std::string robot_name = "activesense_head";
  HeadJointNames joints;
  HeadLinks links;
  double max_joint_speed_rad_s = 1.5707963267948966;  ///< the simulated head's 90 deg/s
};

/// The URDF (XML text) of `head`: its baseline, joint limits and camera mounts, with boxes and
/// cylinders as visuals. Throws core::InvalidArgument for an empty or non-XML-safe name, joint
/// limits that are not finite or a speed that is not positive.
std::string head_urdf(const geometry::StereoHead<double>& head, const HeadDescriptionOptions& options = {});

}  // namespace activesense::ros
