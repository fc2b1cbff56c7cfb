#include "activesense/ros/node_parameters.hpp"

#include <cmath>
#include <map>
#include <string>

#include "activesense/core/error.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"

namespace activesense::ros {

namespace {

// roscpp's NodeHandle::param, with the type taken from the fallback.
template <typename Value>
Value param(const ::ros::NodeHandle& p, const std::string& name, const Value& fallback) {
  return p.param<Value>(name, fallback);
}

// A parameter without a default: throws core::InvalidArgument naming it and `why` when unset.
double required_param(const ::ros::NodeHandle& p, const std::string& name, const std::string& why) {
  double value = 0.0;
  if (!p.getParam(name, value)) throw core::InvalidArgument("~" + name + " is required: " + why);
  return value;
}

CameraTopics camera_topics(const ::ros::NodeHandle& p, const std::string& side, const CameraTopics& fallback,
                           const std::string& transport) {
  CameraTopics topics = fallback;
  topics.image = param(p, side + "_image", fallback.image);
  topics.camera_info = param(p, side + "_camera_info", fallback.camera_info);
  if (transport != "raw" && transport != "compressed") {
    throw core::InvalidArgument("~image_transport must be 'raw' or 'compressed', got '" + transport + "'");
  }
  topics.transport = transport == "raw" ? ImageTransport::raw : ImageTransport::compressed;
  return topics;
}

// ~<group>_command_mode ("trajectory" or "float64"), ~<group>_command_topic, ~<group>_float64_topics
// (a dictionary joint -> topic).
JointCommandTopics command_topics(const ::ros::NodeHandle& p, const std::string& group,
                                  const JointCommandTopics& fallback) {
  JointCommandTopics topics = fallback;
  const std::string mode = param<std::string>(p, group + "_command_mode", "trajectory");
  if (mode != "trajectory" && mode != "float64") {
    throw core::InvalidArgument("~" + group + "_command_mode must be 'trajectory' or 'float64', got '" + mode + "'");
  }
  topics.mode = mode == "trajectory" ? JointCommandMode::trajectory : JointCommandMode::float64;
  topics.trajectory_topic = param(p, group + "_command_topic", fallback.trajectory_topic);
  topics.float64_topics = param(p, group + "_float64_topics", std::map<std::string, std::string>{});
  return topics;
}

geometry::ZoomLensModel<double> lens_model(const ::ros::NodeHandle& p, const std::string& side) {
  const std::string file = param<std::string>(p, side + "_lens_calibration_file", "");
  if (!file.empty()) return geometry::load_lens_calibration(file);
  // Without a calibration file: a parametric lens, every figure of it given (sim.launch gives
  // the simulated robot's).
  const std::string why = "the lens model when ~" + side + "_lens_calibration_file is not set";
  const int width = param(p, "image_width_px", 640), height = param(p, "image_height_px", 480);
  const double wide = required_param(p, "lens_wide_focal_px", why);
  const geometry::PinholeIntrinsics<double> k{wide, wide, 0.5 * (width - 1), 0.5 * (height - 1), width, height};
  return geometry::ZoomLensModel<double>::parametric(k, required_param(p, "lens_zoom_ratio", why),
                                                     required_param(p, "lens_max_position", why), 11,
                                                     required_param(p, "lens_sigma_px", why));
}

double degrees_param(const ::ros::NodeHandle& p, const std::string& name, double fallback_rad) {
  return core::deg_to_rad(param(p, name, core::rad_to_deg(fallback_rad)));
}

geometry::StereoHead<double> head_model(const ::ros::NodeHandle& p) {
  geometry::HeadJointLimits<double> limits;
  limits.tilt_min_rad = degrees_param(p, "tilt_min_deg", limits.tilt_min_rad);
  limits.tilt_max_rad = degrees_param(p, "tilt_max_deg", limits.tilt_max_rad);
  limits.vergence_min_rad = degrees_param(p, "vergence_min_deg", limits.vergence_min_rad);
  limits.vergence_max_rad = degrees_param(p, "vergence_max_deg", limits.vergence_max_rad);
  return geometry::StereoHead<double>(param(p, "head_baseline_m", 0.30), limits);
}

std::chrono::nanoseconds seconds_param(const ::ros::NodeHandle& p, const std::string& name, double fallback_s) {
  const double s = param(p, name, fallback_s);
  if (!(s >= 0.0) || !(s < 1e6)) throw core::InvalidArgument("~" + name + " must be in [0, 1e6) s, got " + std::to_string(s));
  return std::chrono::nanoseconds(std::llround(s * 1e9));
}

}  // namespace

TopicRobotConfiguration robot_configuration(const ::ros::NodeHandle& p) {
  TopicRobotConfiguration c(lens_model(p, "left"), lens_model(p, "right"));
  c.lens_speed_per_s = param(p, "lens_speed_per_s", c.lens_speed_per_s);
  if (!(c.lens_speed_per_s > 0.0)) {
    throw core::InvalidArgument("~lens_speed_per_s must be positive (infinity: unknown), got " +
                                std::to_string(c.lens_speed_per_s));
  }
  RobotTopics& t = c.topics;
  const std::string transport = param<std::string>(p, "image_transport", "raw");
  t.left_camera = camera_topics(p, "left", t.left_camera, transport);
  t.right_camera = camera_topics(p, "right", t.right_camera, transport);
  t.joint_states = param(p, "joint_states", t.joint_states);
  t.head_commands = command_topics(p, "head", t.head_commands);
  t.lens_commands = command_topics(p, "lens", t.lens_commands);
  t.gripper_commands = command_topics(p, "gripper", t.gripper_commands);
  t.base.cmd_vel = param(p, "cmd_vel", t.base.cmd_vel);
  t.base.odometry = param(p, "odom", t.base.odometry);
  c.head = head_model(p);
  c.stereo_slop = seconds_param(p, "stereo_slop_s", 0.005);
  const int queue = param(p, "queue_size", 1);
  if (queue < 1) throw core::InvalidArgument("~queue_size must be at least 1, got " + std::to_string(queue));
  c.camera_queue = std::size_t(queue);
  return c;
}

task::GrippingTaskParameters task_parameters(const ::ros::NodeHandle& p) {
  task::GrippingTaskParameters t;
  t.head_in_base_m = {param(p, "head_in_base_x_m", t.head_in_base_m.x()), param(p, "head_in_base_y_m", t.head_in_base_m.y()),
                      param(p, "head_in_base_z_m", t.head_in_base_m.z())};
  t.object_radius_m = param(p, "object_radius_m", t.object_radius_m);
  t.classification_distance_m = param(p, "classification_distance_m", t.classification_distance_m);
  t.classifier_focal_px = param(p, "classifier_focal_px", t.classifier_focal_px);
  t.final_approach.grip_surface_x_m = param(p, "grip_surface_x_m", t.final_approach.grip_surface_x_m);
  t.vision.zoom_planning = param(p, "zoom_planning", t.vision.zoom_planning);
  t.vision.fixed_focal_px = param(p, "fixed_focal_px", t.vision.fixed_focal_px);
  t.approach.max_speed_m_s = t.circle.max_speed_m_s = param(p, "max_speed_m_s", t.approach.max_speed_m_s);
  t.approach.max_omega_rad_s = t.circle.max_omega_rad_s = degrees_param(p, "max_omega_deg_s", t.approach.max_omega_rad_s);
  t.phase_timeout_s = param(p, "phase_timeout_s", t.phase_timeout_s);
  t.measure_pause_s = param(p, "measure_pause_s", t.measure_pause_s);
  t.head_follow.stall_s = param(p, "head_stall_s", t.head_follow.stall_s);
  t.device_timeout = seconds_param(p, "device_timeout_s", 1.0);
  t.validate();
  return t;
}

}  // namespace activesense::ros
