#include "activesense/ros/head_description.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"

namespace activesense::ros {

namespace {

using Isometry = geometry::StereoHead<double>::Isometry;

// Names go into XML attributes unescaped: letters, digits and _ / . - only.
const std::string& checked_name(const std::string& what, const std::string& name) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '.' || c == '-';
  });
  if (!plain) throw core::InvalidArgument(what + " '" + name + "' must be letters, digits, _ / . or -");
  return name;
}

// The shortest text that reads back as the same double.
std::string number(double value) {
  core::require_finite("a number of the URDF", value);
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

// URDF's origin: xyz, and rpy with R = Rz(yaw) Ry(pitch) Rx(roll).
std::string origin(const Isometry& pose) {
  const Eigen::Matrix3d r = pose.linear();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll = 0.0, yaw = 0.0;
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {  // pitch at +-90 degrees: only roll -+ yaw is defined; yaw 0
    roll = std::atan2(-r(1, 2), r(1, 1));
  }
  const Eigen::Vector3d t = pose.translation();
  // + 0.0: no "-0" in the file.
  return "<origin xyz=\"" + number(t.x() + 0.0) + " " + number(t.y() + 0.0) + " " + number(t.z() + 0.0) + "\" rpy=\"" +
         number(roll + 0.0) + " " + number(pitch + 0.0) + " " + number(yaw + 0.0) + "\"/>";
}

Isometry translation(double x, double y, double z) {
  Isometry pose = Isometry::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

}  // namespace

HeadLinks HeadLinks::with_prefix(const std::string& prefix) const {
  HeadLinks links = *this;
  for (std::string* name : {&links.head, &links.tilt, &links.vergence[0], &links.vergence[1], &links.camera[0],
                            &links.camera[1], &links.optical[0], &links.optical[1]}) {
    *name = prefix + *name;
  }
  return links;
}

std::string head_urdf(const geometry::StereoHead<double>& head, const HeadDescriptionOptions& options) {
  core::require_positive("max_joint_speed_rad_s", options.max_joint_speed_rad_s);
  const HeadLinks& l = options.links;
  const HeadJointNames& j = options.joints;
  for (const std::string* name : {&l.head, &l.tilt, &l.vergence[0], &l.vergence[1], &l.camera[0], &l.camera[1],
                                  &l.optical[0], &l.optical[1]}) {
    checked_name("link", *name);
  }
  for (const std::string* name : {&j.tilt, &j.vergence_left, &j.vergence_right}) checked_name("joint", *name);
  checked_name("robot name", options.robot_name);

  const auto& limits = head.limits();
  for (const auto& [name, value] : {std::pair<const char*, double>{"tilt_min_rad", limits.tilt_min_rad},
                                    {"tilt_max_rad", limits.tilt_max_rad},
                                    {"vergence_min_rad", limits.vergence_min_rad},
                                    {"vergence_max_rad", limits.vergence_max_rad}}) {
    core::require_finite(name, value);  // URDF's limits are numbers
  }
  const double half = 0.5 * head.baseline_m();
  const std::string speed = number(options.max_joint_speed_rad_s);
  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n"
       << "<!-- The ActiveSense stereo head (geometry::StereoHead): written by activesense_head_description. -->\n"
       << "<robot name=\"" << options.robot_name << "\">\n"
       << "  <material name=\"activesense_grey\"><color rgba=\"0.35 0.35 0.38 1\"/></material>\n"
       << "  <material name=\"activesense_lens\"><color rgba=\"0.1 0.1 0.1 1\"/></material>\n"
       << "  <link name=\"" << l.head << "\"/>\n"
       // The tilt link carries the bar between the vergence axes, below them.
       << "  <link name=\"" << l.tilt << "\">\n"
       << "    <visual>" << origin(translation(0.0, 0.0, -0.03)) << "<geometry><box size=\"0.04 "
       << number(head.baseline_m() + 0.06) << " 0.015\"/></geometry><material name=\"activesense_grey\"/></visual>\n"
       << "  </link>\n"
       << "  <joint name=\"" << j.tilt << "\" type=\"revolute\">\n"
       << "    <parent link=\"" << l.head << "\"/><child link=\"" << l.tilt << "\"/>\n"
       << "    " << origin(Isometry::Identity()) << "<axis xyz=\"0 1 0\"/>\n"
       << "    <limit lower=\"" << number(limits.tilt_min_rad) << "\" upper=\"" << number(limits.tilt_max_rad)
       << "\" effort=\"0\" velocity=\"" << speed << "\"/>\n"
       << "  </joint>\n";
  const std::array<std::string, 2> vergence_joint{j.vergence_left, j.vergence_right};
  for (int i = 0; i < 2; ++i) {
    const auto side = i == 0 ? geometry::Side::left : geometry::Side::right;
    const auto index = std::size_t(i);
    urdf << "  <link name=\"" << l.vergence[index] << "\"/>\n"
         << "  <joint name=\"" << vergence_joint[index] << "\" type=\"revolute\">\n"
         << "    <parent link=\"" << l.tilt << "\"/><child link=\"" << l.vergence[index] << "\"/>\n"
         << "    " << origin(translation(0.0, i == 0 ? half : -half, 0.0)) << "<axis xyz=\"0 0 1\"/>\n"
         << "    <limit lower=\"" << number(limits.vergence_min_rad) << "\" upper=\""
         << number(limits.vergence_max_rad) << "\" effort=\"0\" velocity=\"" << speed << "\"/>\n"
         << "  </joint>\n"
         // The camera body behind the optical centre, the lens ahead of it (a cylinder's axis is z).
         << "  <link name=\"" << l.camera[index] << "\">\n"
         << "    <visual>" << origin(translation(-0.045, 0.0, 0.0))
         << "<geometry><box size=\"0.07 0.045 0.045\"/></geometry><material name=\"activesense_grey\"/></visual>\n"
         << "    <visual><origin xyz=\"0.02 0 0\" rpy=\"0 1.5707963267948966 0\"/>"
         << "<geometry><cylinder radius=\"0.018\" length=\"0.04\"/></geometry><material name=\"activesense_lens\"/>"
         << "</visual>\n"
         << "  </link>\n"
         << "  <joint name=\"" << l.camera[index] << "_mount\" type=\"fixed\">\n"
         << "    <parent link=\"" << l.vergence[index] << "\"/><child link=\"" << l.camera[index] << "\"/>\n"
         << "    " << origin(head.mount(side)) << "\n"
         << "  </joint>\n"
         << "  <link name=\"" << l.optical[index] << "\"/>\n"
         << "  <joint name=\"" << l.optical[index] << "_joint\" type=\"fixed\">\n"
         << "    <parent link=\"" << l.camera[index] << "\"/><child link=\"" << l.optical[index] << "\"/>\n"
         << "    <origin xyz=\"0 0 0\" rpy=\"-1.5707963267948966 0 -1.5707963267948966\"/>\n"
         << "  </joint>\n";
  }
  urdf << "</robot>\n";
  return urdf.str();
}

}  // namespace activesense::ros
