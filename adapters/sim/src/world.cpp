#include "activesense/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

using geometry::Side;

double step_toward(double from, double to, double max_step) { return from + std::clamp(to - from, -max_step, max_step); }

// pose (+) displacement, the displacement given in the pose's own frame.
hw::Pose2 compose(const hw::Pose2& pose, const hw::Pose2& d) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return {pose.x_m + c * d.x_m - s * d.y_m, pose.y_m + s * d.x_m + c * d.y_m,
          core::wrap_pi(pose.yaw_rad + d.yaw_rad)};
}

// The base's frame in the world at `pose` (z up, on the floor).
Eigen::Isometry3d world_from(const hw::Pose2& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  t.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

// The ideal lens of the design, both sides: the focal length geometric in the motor position.
geometry::ZoomLensModel<double> design_lens(const RobotParameters& r) {
  r.validate();
  const geometry::PinholeIntrinsics<double> wide{r.wide_focal_px, r.wide_focal_px, 0.5 * (r.width - 1),
                                                 0.5 * (r.height - 1), r.width, r.height};
  return geometry::ZoomLensModel<double>::parametric(wide, r.zoom_ratio, r.lens_range, 11, r.calibrated_sigma_px);
}

}  // namespace

void RobotParameters::validate() const {
  for (const auto& [name, value] :
       {std::pair{"max_speed_m_s", max_speed_m_s}, {"max_omega_rad_s", max_omega_rad_s},
        {"max_acceleration_m_s2", max_acceleration_m_s2},
        {"max_angular_acceleration_rad_s2", max_angular_acceleration_rad_s2}, {"baseline_m", baseline_m},
        {"head_speed_rad_s", head_speed_rad_s}, {"wide_focal_px", wide_focal_px}, {"lens_range", lens_range},
        {"lens_speed_per_s", lens_speed_per_s}, {"calibrated_sigma_px", calibrated_sigma_px},
        {"gripper_motion_s", gripper_motion_s}, {"lift_motion_s", lift_motion_s}, {"lift_height_m", lift_height_m},
        {"gripper_max_lateral_m", gripper_max_lateral_m}}) {
    core::require_positive(name, value);
  }
  for (const auto& [name, value] : {std::pair{"slip_sd", slip_sd}, {"motion_noise_sd", motion_noise_sd},
                                    {"head_latency_s", head_latency_s}, {"encoder_noise_rad", encoder_noise_rad},
                                    {"lens_latency_s", lens_latency_s}, {"processing_s", processing_s},
                                    {"gripper_min_intrusion_m", gripper_min_intrusion_m}}) {
    core::require(std::isfinite(value) && value >= 0.0, name, value, "must be finite and non-negative");
  }
  core::require(processing_s < 10.0, "processing_s", processing_s, "must be below 10 s");
  core::require(gripper_mouth_x_m > gripper_palm_x_m, "gripper_mouth_x_m", gripper_mouth_x_m,
                "must be ahead of gripper_palm_x_m");
  core::require(zoom_ratio > 1.0, "zoom_ratio", zoom_ratio, "must be above 1");
  core::require(width >= 16 && height >= 16, "image size", width * height, "must be at least 16x16");
}

World::World(const WorldParameters& parameters)
    : parameters_(parameters), scene_(parameters.object, parameters.lighting), rng_(parameters.seed), head_(parameters.robot.baseline_m),
      true_head_(draw_true_head(head_, parameters.head_error, rng_)),
      lenses_{{draw_lens(design_lens(parameters.robot), parameters.lens_error, rng_),
               draw_lens(design_lens(parameters.robot), parameters.lens_error, rng_)}},
      period_ns_(std::llround(parameters.render.frame_period_s * 1e9)),
      processing_ns_(std::llround(parameters.robot.processing_s * 1e9)) {
  const auto& render = parameters_.render;
  core::require(render.frame_period_s > 1e-4 && render.frame_period_s < 1.0, "frame_period_s",
                render.frame_period_s, "must be in (1e-4, 1) s");
  core::require(render.exposure_s >= 0.0 && render.exposure_s <= render.frame_period_s, "exposure_s",
                render.exposure_s, "must be in [0, frame_period_s]");
  // The task takes the first frame that arrives once it is done with the last one.
  frames_per_estimate_ = std::max<int>(1, int((processing_ns_ + period_ns_ - 1) / period_ns_));
  core::require(render.noise_sd >= 0.0 && render.noise_sd < 50.0, "noise_sd", render.noise_sd, "must be in [0, 50)");
  core::require(render.blur_sigma_px >= 0.0 && render.blur_sigma_px < 10.0, "blur_sigma_px", render.blur_sigma_px,
                "must be in [0, 10)");
  core::require(std::abs(render.lighting_amplitude) < 0.9, "lighting_amplitude", render.lighting_amplitude,
                "must be below 0.9");
  core::require_positive("lighting_period_s", render.lighting_period_s);
  render.auto_exposure.validate();
  core::require(parameters_.robot_start.all_finite(), "robot_start", parameters_.robot_start.x_m, "must be finite");
  parameters_.body.validate();
  jaw_half_gap_m_ = parameters_.body.jaw_open_half_gap_m;
  scene_.set_object_pose(parameters_.object_pose.x_m, parameters_.object_pose.y_m, parameters_.object_pose.yaw_rad);

  const auto& robot = parameters_.robot;
  std::normal_distribution<double> unit(0.0, 1.0);
  slip_scale_ = 1.0 + robot.slip_sd * unit(rng_);
  noise_.resize(std::size_t(1) << 20);
  for (auto& n : noise_) n = std::int8_t(std::clamp(std::lround(render.noise_sd * unit(rng_)), -127L, 127L));
  pose_ = previous_pose_ = parameters_.robot_start;
}

void World::step() {
  // The interval [now, now + dt] runs with the commands that have arrived by now.
  const double dt = parameters_.render.frame_period_s;
  previous_joints_ = joints_;
  previous_pose_ = pose_;
  step_head(dt);
  step_lenses(dt);
  step_base(dt);
  ++frame_;
  step_gripper();
}

// ---------------------------------------------------------------- images

Eigen::Isometry3d World::world_from_base() const { return world_from(pose_); }

WorldCamera World::camera(Side side) const { return camera(side, pose_, joints_); }

WorldCamera World::camera(Side side, const hw::Pose2& base, const geometry::HeadJointState<double>& joints) const {
  Eigen::Isometry3d base_from_head = Eigen::Isometry3d::Identity();
  base_from_head.translation() = parameters_.robot.head_in_base_m;
  const int i = index(side);
  return {world_from(base) * base_from_head * true_head_.head.head_from_camera(side, joints),
          lenses_[i].truth.intrinsics(lens_position_[i]), distortion_k1(i)};
}

// The exposure [now - e, now]: the head and the base move linearly between the previous frame
// and this one, so the camera at the exposure's start is the fraction e / period back toward the
// previous frame's. The point the image centre shows at the end appears at p0 at the start; the
// image integrates the scene moving from p0 to the centre, a box blur along that motion (the
// image motion of the fixated point; a rotation moves the whole image nearly alike, a translation
// the nearer surfaces more). The zoom's change over the exposure is not modelled.
void World::motion_blur(Side side, cv::Mat& image) const {
  const double a = parameters_.render.exposure_s / parameters_.render.frame_period_s;
  if (!(a > 0.0) || frame_ == 0) return;
  const auto back = [a](double now, double before) { return now + a * (before - now); };
  const hw::Pose2 base{back(pose_.x_m, previous_pose_.x_m), back(pose_.y_m, previous_pose_.y_m),
                       pose_.yaw_rad + a * core::wrap_pi(previous_pose_.yaw_rad - pose_.yaw_rad)};
  const geometry::HeadJointState<double> joints{back(joints_.tilt_rad, previous_joints_.tilt_rad),
                                                back(joints_.vergence_left_rad, previous_joints_.vergence_left_rad),
                                                back(joints_.vergence_right_rad, previous_joints_.vergence_right_rad)};
  const WorldCamera end = camera(side), start = camera(side, base, joints);
  const Eigen::Vector2d centre(end.intrinsics.cx, end.intrinsics.cy);
  const Hit hit = scene_.trace(end, centre.x(), centre.y());
  const Eigen::Vector3d in_start = start.world_from_camera.inverse() * hit.point;
  if (!(in_start.z() > 0.0)) return;
  Eigen::Vector2d motion = centre - start.pixel(in_start);  // from p0 to the centre
  // Motions beyond half the image (a fast turn at full zoom) are blurred by half the image.
  const double most = 0.5 * std::max(image.cols, image.rows);
  const double length = std::min(motion.norm(), most);
  if (!(length >= 0.5)) return;
  motion *= length / motion.norm();
  // I(x) = mean over u in [0, 1] of S(x + u motion): a line kernel anchored at its start, the
  // line's samples splatted bilinearly (one pixel of margin all round).
  const int reach_x = int(std::ceil(std::abs(motion.x()))) + 1, reach_y = int(std::ceil(std::abs(motion.y()))) + 1;
  cv::Mat kernel = cv::Mat::zeros(2 * reach_y + 1, 2 * reach_x + 1, CV_32F);
  const int samples = 4 * int(std::ceil(length)) + 1;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector2d p = (double(k) / (samples - 1)) * motion;
    const double x = reach_x + p.x(), y = reach_y + p.y();
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = float(x - x0), fy = float(y - y0);
    kernel.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    kernel.at<float>(y0, x0 + 1) += fx * (1 - fy);
    kernel.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    kernel.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  kernel /= cv::sum(kernel)[0];
  cv::filter2D(image, image, -1, kernel, cv::Point(reach_x, reach_y), 0.0, cv::BORDER_REPLICATE);
}

double World::distortion_k1(int i) const {
  const auto& lens = lenses_[i].truth;
  const double t = (lens_position_[i] - lens.min_position()) / (lens.max_position() - lens.min_position());
  return lenses_[i].distortion_k1_wide * (1.0 - t);
}

double World::lighting_gain() const {
  const auto& r = parameters_.render;
  return 1.0 + r.lighting_amplitude * std::sin(core::two_pi<double> * now().seconds() / r.lighting_period_s);
}

void AutoExposure::validate() const {
  core::require(target_grey > 0.0 && target_grey < 255.0, "target_grey", target_grey, "must be in (0, 255)");
  core::require(std::isfinite(time_constant_s) && time_constant_s >= 0.0, "time_constant_s", time_constant_s,
                "must be finite and non-negative");
  core::require(min_gain > 0.0 && min_gain <= 1.0 && max_gain >= 1.0 && std::isfinite(max_gain), "auto-exposure gains",
                min_gain, "must hold 1: 0 < min_gain <= 1 <= max_gain, finite");
}

// The camera's exposure control after an image: the gain moves `fraction` of the way (in log
// space) toward target_grey over the image's mean grey level (every fourth pixel of every fourth
// row, before blur and noise).
void World::adjust_exposure(int i, const cv::Mat& image, double fraction) {
  const auto& control = parameters_.render.auto_exposure;
  double sum = 0.0;
  int count = 0;
  for (int v = 1; v < image.rows; v += 4) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(v);
    for (int u = 1; u < image.cols; u += 4, ++count) sum += row[u];
  }
  const double mean = std::max(sum / std::max(count, 1), 0.5);
  exposure_gain_[i] = std::clamp(exposure_gain_[i] * std::pow(control.target_grey / mean, fraction), control.min_gain,
                                 control.max_gain);
}

void World::finish_image(cv::Mat& image) {
  if (parameters_.render.blur_sigma_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), parameters_.render.blur_sigma_px);
  }
  if (parameters_.render.noise_sd > 0.0) {
    const std::size_t n = image.total();
    std::uniform_int_distribution<std::size_t> offset(0, noise_.size() - n);
    const std::int8_t* noise = noise_.data() + offset(rng_);
    std::uint8_t* pixel = image.ptr<std::uint8_t>();
    for (std::size_t i = 0; i < n; ++i) pixel[i] = cv::saturate_cast<std::uint8_t>(int(pixel[i]) + noise[i]);
  }
}

const cv::Mat& World::image(Side side) {
  const int i = index(side);
  if (rendered_frame_[i] != frame_) {
    images_[i] = cv::Mat();  // a new buffer: frames handed out earlier stay valid
    const WorldCamera view = camera(side);
    const double tau = parameters_.render.auto_exposure.time_constant_s;
    const bool first = rendered_frame_[i] == ~0ull;
    const std::vector<BodyBox> bodies = bodies_in_view();
    if (first && tau > 0.0) {
      // The first image at the settled gain: the camera's control ran before the run.
      scene_.render(view, lighting_gain() * exposure_gain_[i], images_[i], bodies);
      adjust_exposure(i, images_[i], 1.0);
    }
    scene_.render(view, lighting_gain() * exposure_gain_[i], images_[i], bodies);
    if (tau > 0.0) {
      const double dt = double(first ? 1 : frame_ - rendered_frame_[i]) * parameters_.render.frame_period_s;
      adjust_exposure(i, images_[i], 1.0 - std::exp(-dt / tau));
    }
    motion_blur(side, images_[i]);
    finish_image(images_[i]);
    rendered_frame_[i] = frame_;
  }
  return images_[i];
}

WorldCamera World::turntable_camera(double pose_rad, const TurntableView& view) const {
  core::require_positive("distance_m", view.distance_m);
  core::require_positive("focal_px", view.focal_px);
  core::require(std::isfinite(pose_rad), "pose_rad", pose_rad, "must be finite");
  const Eigen::Vector3d centre = scene_.object_centre();
  const double bearing = scene_.object_yaw_rad() - pose_rad;  // from the camera to the object
  const Eigen::Vector3d eye(centre.x() - view.distance_m * std::cos(bearing),
                            centre.y() - view.distance_m * std::sin(bearing), view.camera_height_m);
  const Eigen::Vector3d forward = (centre - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  WorldCamera camera;
  camera.world_from_camera.linear() << right, forward.cross(right), forward;
  camera.world_from_camera.translation() = eye;
  const auto& r = parameters_.robot;
  camera.intrinsics = {view.focal_px, view.focal_px, 0.5 * (r.width - 1), 0.5 * (r.height - 1), r.width, r.height};
  return camera;
}

cv::Mat World::turntable(double pose_rad, const TurntableView& view, double gain) {
  cv::Mat image;
  scene_.render(turntable_camera(pose_rad, view), gain, image);
  finish_image(image);
  return image;
}

cv::Mat World::turntable_mask(double pose_rad, const TurntableView& view, const cv::Rect& box) const {
  const WorldCamera camera = turntable_camera(pose_rad, view);
  cv::Mat mask(box.size(), CV_8U);
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const Surface s = scene_.trace(camera, box.x + x, box.y + y).surface;
      mask.at<std::uint8_t>(y, x) = s == Surface::object_side || s == Surface::object_top ? 255 : 0;
    }
  }
  return mask;
}

// ---------------------------------------------------------------- head and lenses

void World::command_head(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds) {
  head_goals_.push_back(
      {now().ns() + processing_ns_ + std::llround(parameters_.robot.head_latency_s * 1e9), goal, speeds});
}

void World::step_head(double dt) {
  while (!head_goals_.empty() && head_goals_.front().apply_ns <= now().ns()) {
    // The motors servo on their encoders: the true goal is the commanded reading less the offset.
    const auto& goal = head_goals_.front().goal;
    const auto& offset = true_head_.encoder_offset_rad;
    joint_goal_ = {goal.tilt_rad - offset.tilt_rad, goal.vergence_left_rad - offset.vergence_left_rad,
                   goal.vergence_right_rad - offset.vergence_right_rad};
    joint_speeds_ = head_goals_.front().speeds;
    head_goals_.pop_front();
  }
  const double top = parameters_.robot.head_speed_rad_s;
  const auto speed = [top](double requested) { return requested > 0.0 ? std::min(requested, top) : top; };
  joints_.tilt_rad = step_toward(joints_.tilt_rad, joint_goal_.tilt_rad, speed(joint_speeds_.tilt_rad_s) * dt);
  joints_.vergence_left_rad = step_toward(joints_.vergence_left_rad, joint_goal_.vergence_left_rad,
                                          speed(joint_speeds_.vergence_rad_s) * dt);
  joints_.vergence_right_rad = step_toward(joints_.vergence_right_rad, joint_goal_.vergence_right_rad,
                                           speed(joint_speeds_.vergence_rad_s) * dt);
}

hw::HeadState World::head_reading() {
  std::normal_distribution<double> noise(0.0, parameters_.robot.encoder_noise_rad);
  hw::HeadState state;
  const auto& offset = true_head_.encoder_offset_rad;
  state.joints = {joints_.tilt_rad + offset.tilt_rad + noise(rng_),
                  joints_.vergence_left_rad + offset.vergence_left_rad + noise(rng_),
                  joints_.vergence_right_rad + offset.vergence_right_rad + noise(rng_)};
  state.moving = !head_goals_.empty() || joints_.tilt_rad != joint_goal_.tilt_rad ||
                 joints_.vergence_left_rad != joint_goal_.vergence_left_rad ||
                 joints_.vergence_right_rad != joint_goal_.vergence_right_rad;
  state.stamp = now();
  return state;
}

void World::command_lens(Side side, double position) {
  lens_goals_[index(side)].push_back({now().ns() + processing_ns_ + std::llround(parameters_.robot.lens_latency_s * 1e9),
                                      lenses_[index(side)].calibration.clamp_position(position)});
}

bool World::lens_moving(Side side) const {
  const int i = index(side);
  return !lens_goals_[i].empty() || lens_position_[i] != lens_goal_[i];
}

void World::step_lenses(double dt) {
  for (int i = 0; i < 2; ++i) {
    while (!lens_goals_[i].empty() && lens_goals_[i].front().apply_ns <= now().ns()) {
      lens_goal_[i] = lens_goals_[i].front().position;
      lens_goals_[i].pop_front();
    }
    lens_position_[i] = step_toward(lens_position_[i], lens_goal_[i], parameters_.robot.lens_speed_per_s * dt);
  }
}

// ---------------------------------------------------------------- base

void World::command_base_velocity(const hw::BaseVelocity& velocity) {
  base_goals_.push_back({now().ns() + processing_ns_, velocity});
}

// The motors' brake: at once, and the velocity commands on their way are dropped.
void World::stop_base() {
  base_goals_.clear();
  commanded_velocity_ = {};
  velocity_ = {};
}

hw::Odometry World::odometry() const {
  const bool moving = velocity_.vx_m_s != 0.0 || velocity_.vy_m_s != 0.0 || velocity_.omega_rad_s != 0.0;
  return {odometry_, velocity_, moving, now()};
}

void World::step_base(double dt) {
  const auto& r = parameters_.robot;
  while (!base_goals_.empty() && base_goals_.front().apply_ns <= now().ns()) {
    commanded_velocity_ = base_goals_.front().velocity;
    base_goals_.pop_front();
  }
  // Acceleration limits, then the speed limits.
  hw::BaseVelocity target = commanded_velocity_;
  const double linear = std::hypot(target.vx_m_s, target.vy_m_s);
  if (linear > r.max_speed_m_s) {
    target.vx_m_s *= r.max_speed_m_s / linear;
    target.vy_m_s *= r.max_speed_m_s / linear;
  }
  target.omega_rad_s = std::clamp(target.omega_rad_s, -r.max_omega_rad_s, r.max_omega_rad_s);
  const double dvx = target.vx_m_s - velocity_.vx_m_s, dvy = target.vy_m_s - velocity_.vy_m_s;
  const double dv = std::hypot(dvx, dvy), max_dv = r.max_acceleration_m_s2 * dt;
  const double k = dv > max_dv ? max_dv / dv : 1.0;
  velocity_.vx_m_s += k * dvx;
  velocity_.vy_m_s += k * dvy;
  velocity_.omega_rad_s = step_toward(velocity_.omega_rad_s, target.omega_rad_s, r.max_angular_acceleration_rad_s2 * dt);

  // The wheels' step, which odometry integrates; the true step slips and is noisy.
  const hw::Pose2 wheels{velocity_.vx_m_s * dt, velocity_.vy_m_s * dt, velocity_.omega_rad_s * dt};
  std::normal_distribution<double> noise(0.0, r.motion_noise_sd);
  const hw::Pose2 actual{wheels.x_m * slip_scale_ * (1.0 + noise(rng_)), wheels.y_m * slip_scale_ * (1.0 + noise(rng_)),
                         wheels.yaw_rad * slip_scale_ * (1.0 + noise(rng_))};
  const hw::Pose2 next = compose(pose_, actual);
  // A step into the stand or the standing object: faster than the knock-over speed (measured
  // where the robot meets it) it knocks the object off the stand; what is still in the way then
  // stops the base (the wheels stall: the odometry stays). A step that keeps a contact is free
  // only when it moves the base's centre away from what it touches.
  if (const unsigned met = blocking(pose_, next)) {
    const Eigen::Vector2d xy = met & meets_stand ? scene_.stand_xy() : scene_.object_xy();
    const Eigen::Vector3d at(xy.x(), xy.y(), 0.0);
    const double speed = ((world_from(next).inverse() * at) - (world_from(pose_).inverse() * at)).norm() / dt;
    if (object_on_stand() && speed > parameters_.body.knock_over_speed_m_s) {
      const Eigen::Vector2d moved(next.x_m - pose_.x_m, next.y_m - pose_.y_m);
      knock_over(moved.norm() > 1e-9 ? moved : Eigen::Vector2d(xy.x() - pose_.x_m, xy.y() - pose_.y_m));
    }
    if (blocking(pose_, next)) {
      velocity_ = {};
      ++blocked_steps_;
      return;
    }
  }
  odometry_ = compose(odometry_, wheels);
  pose_ = next;
  if (holding_) {
    const Eigen::Vector3d p = world_from_base() * held_in_base_;
    const Eigen::Vector2d stand = scene_.stand_xy();
    scene_.set_object_pose(p.x(), p.y(), pose_.yaw_rad + held_yaw_in_base_);
    scene_.set_stand_xy(stand);
  }
}

// ---------------------------------------------------------------- gripper

void World::command_gripper(GripperAction action) {
  const auto& r = parameters_.robot;
  const double duration =
      action == GripperAction::open || action == GripperAction::close ? r.gripper_motion_s : r.lift_motion_s;
  gripper_busy_until_ns_ = now().ns() + processing_ns_ + std::llround(duration * 1e9);
  pending_ = action;
  pending_valid_ = true;
}

void World::step_gripper() {
  if (!pending_valid_ || now().ns() < gripper_busy_until_ns_) return;
  pending_valid_ = false;
  const GroundTruth t = truth();
  const auto& r = parameters_.robot;
  switch (pending_) {
    case GripperAction::close: {
      closed_ = true;
      jaw_half_gap_m_ = closing_half_gap();
      const Eigen::Vector3d in_base = world_from_base().inverse() * t.object_world;
      const bool inside = t.grip_position_m >= r.gripper_min_intrusion_m &&
                          t.grip_position_m <= r.gripper_mouth_x_m - r.gripper_palm_x_m &&
                          std::abs(in_base.y()) <= r.gripper_max_lateral_m;
      if (!lifted_ && !knocked_over_ && inside &&
          std::abs(t.grip_angle_error_rad) <= parameters_.object.grip_acceptance_rad) {
        holding_ = true;
        held_in_base_ = Eigen::Vector3d(in_base.x(), in_base.y(), 0.0);
        held_yaw_in_base_ = core::wrap_pi(scene_.object_yaw_rad() - pose_.yaw_rad);
      }
      break;
    }
    case GripperAction::open:
      closed_ = false;
      jaw_half_gap_m_ = parameters_.body.jaw_open_half_gap_m;
      holding_ = false;
      break;
    case GripperAction::lift:
      lifted_ = true;
      gripper_lift_m_ = r.lift_height_m;
      if (holding_) scene_.set_object_height_offset(r.lift_height_m);
      break;
    case GripperAction::lower:
      lifted_ = false;
      if (holding_) {
        // Back on the stand when above it, otherwise down to the floor.
        const bool over_stand = (scene_.object_xy() - scene_.stand_xy()).norm() < parameters_.object.stand_radius_m;
        scene_.set_object_height_offset(over_stand ? 0.0 : -parameters_.object.stand_height_m);
      }
      // Down with the object (to the stand or the floor), or to the jaws' lowered height.
      gripper_lift_m_ = holding_ ? scene_.object_height_offset() : 0.0;
      break;
  }
}

hw::GripperState World::gripper_state() const {
  hw::GripperState state;
  state.closed = closed_;
  state.lifted = lifted_;
  state.holding = holding_;
  state.busy = pending_valid_;
  if (holding_) state.grip_position_m = parameters_.robot.gripper_mouth_x_m - held_in_base_.x();
  state.stamp = now();
  return state;
}

// ---------------------------------------------------------------- ground truth

Eigen::Isometry3d World::world_from_head() const {
  Eigen::Isometry3d base_from_head = Eigen::Isometry3d::Identity();
  base_from_head.translation() = parameters_.robot.head_in_base_m;
  return world_from_base() * base_from_head;
}

Hit World::seen_at(geometry::Side side, const Eigen::Vector2d& px) const {
  core::require(px.allFinite(), "px", px.norm(), "must be finite");
  const std::vector<BodyBox> bodies = bodies_in_view();
  Hit hit = scene_.trace(camera(side), px.x(), px.y(), bodies);
  const Eigen::Isometry3d head_from_world = world_from_head().inverse();
  hit.point = head_from_world * hit.point;
  hit.normal = head_from_world.linear() * hit.normal;
  return hit;
}

GroundTruth World::truth() const {
  GroundTruth t;
  t.stamp = now();
  t.robot = pose_;
  t.object_world = scene_.object_centre();
  const Eigen::Isometry3d world_from_head = this->world_from_head();
  t.object_in_head = world_from_head.inverse() * t.object_world;
  const Eigen::Vector3d head = world_from_head.translation();
  const double bearing = std::atan2(t.object_world.y() - head.y(), t.object_world.x() - head.x());
  t.object_pose_rad = core::wrap_two_pi(scene_.object_yaw_rad() - bearing);
  t.gripper_pose_rad = core::wrap_two_pi(scene_.object_yaw_rad() - pose_.yaw_rad);
  double best = core::two_pi<double>;
  for (const double g : parameters_.object.grip_poses_rad) {
    const double e = core::circular_difference(t.gripper_pose_rad, g);
    if (std::abs(e) < std::abs(best)) best = e;
  }
  t.grip_angle_error_rad = best;
  t.joints = joints_;
  for (int i = 0; i < 2; ++i) {
    const Side side = i == 0 ? Side::left : Side::right;
    t.cameras[i] = {true_head_.head.head_from_camera(side, joints_), lenses_[i].truth.intrinsics(lens_position_[i])};
    t.focal_px[i] = t.cameras[i].intrinsics.fx;
    t.distortion_k1[i] = distortion_k1(i);
    t.exposure_gain[i] = exposure_gain_[i];
  }
  t.holding = holding_;
  t.grip_position_m = parameters_.robot.gripper_mouth_x_m - (world_from_base().inverse() * t.object_world).x();
  t.knocked_over = knocked_over_;
  t.blocked_steps = blocked_steps_;
  return t;
}

// ---------------------------------------------------------------- bodies

std::vector<BodyBox> World::gripper_bodies() const { return gripper_bodies(pose_); }

std::vector<BodyBox> World::bodies_in_view() const {
  return parameters_.body.visible ? gripper_bodies() : std::vector<BodyBox>{};
}

std::vector<BodyBox> World::gripper_bodies(const hw::Pose2& pose) const {
  const auto& r = parameters_.robot;
  std::vector<BodyBox> boxes =
      gripper_boxes(parameters_.body, r.gripper_palm_x_m, r.gripper_mouth_x_m, jaw_half_gap_m_, gripper_lift_m_);
  const Eigen::Isometry3d world_from_base = world_from(pose);
  for (auto& box : boxes) box.pose = world_from_base * box.pose;
  return boxes;
}

double World::closing_half_gap() const {
  // On the object when it is between the jaws (held or not; 1 mm off its surface, the jaws
  // centred on the base's line), otherwise on nothing.
  const auto& r = parameters_.robot;
  const auto& body = parameters_.body;
  const auto& o = parameters_.object;
  const Eigen::Vector3d in_base = world_from_base().inverse() * scene_.object_centre();
  const double across = half_extent_along({scene_.object_xy(), o.semi_axis_x_m, o.semi_axis_y_m, scene_.object_yaw_rad()},
                                          pose_.yaw_rad + 0.5 * core::pi<double>);
  const double reach = std::max(o.semi_axis_x_m, o.semi_axis_y_m);
  const bool between = in_base.x() > r.gripper_palm_x_m - reach && in_base.x() < r.gripper_mouth_x_m + reach &&
                       std::abs(in_base.y()) < body.jaw_open_half_gap_m;
  return between ? std::min(body.jaw_open_half_gap_m, 0.001 + across + std::abs(in_base.y()))
                 : body.jaw_closed_half_gap_m;
}

bool World::object_on_stand() const {
  return !holding_ && !knocked_over_ && scene_.object_height_offset() == 0.0 &&
         (scene_.object_xy() - scene_.stand_xy()).norm() < parameters_.object.stand_radius_m;
}

unsigned World::contact(const hw::Pose2& pose) const {
  const auto& body = parameters_.body;
  if (!body.collisions) return 0u;
  const auto& o = parameters_.object;
  const double stand_r = o.stand_radius_m;
  unsigned met = footprint_meets(base_footprint(body, pose), {scene_.stand_xy(), stand_r, stand_r, 0.0}) ? meets_stand : 0u;
  if (!object_on_stand()) return met;
  // The gripper's boxes against the object's cross-section, where the jaws are at its height.
  const double jaw_low = body.gripper_height_m + gripper_lift_m_ - 0.5 * body.jaw_height_m;
  if (jaw_low + body.jaw_height_m < o.stand_height_m || jaw_low > o.stand_height_m + o.height_m) return met;
  const Ellipse object{scene_.object_xy(), o.semi_axis_x_m, o.semi_axis_y_m, scene_.object_yaw_rad()};
  for (const auto& box : gripper_bodies(pose)) {
    if (footprint_meets(box, object)) return met | meets_object;
  }
  return met;
}

unsigned World::blocking(const hw::Pose2& from, const hw::Pose2& to) const {
  const unsigned before = contact(from), after = contact(to);
  unsigned blocked = after & ~before;
  // A contact kept: blocked unless the obstacle's centre moves away from the base's.
  const auto away = [&](const Eigen::Vector2d& xy) {
    const Eigen::Vector3d at(xy.x(), xy.y(), 0.0);
    return (world_from(to).inverse() * at).head<2>().norm() > (world_from(from).inverse() * at).head<2>().norm();
  };
  if ((after & before & meets_stand) && !away(scene_.stand_xy())) blocked |= meets_stand;
  if ((after & before & meets_object) && !away(scene_.object_xy())) blocked |= meets_object;
  return blocked;
}

void World::knock_over(const Eigen::Vector2d& push) {
  knocked_over_ = true;
  // Off the stand, 25 cm on along the push (the fallen object is drawn upright on the floor;
  // where it is, near a wall).
  const Eigen::Vector2d stand = scene_.stand_xy();
  Eigen::Vector2d to = scene_.object_xy() + 0.25 * push.normalized();
  if (!Scene::placeable(to)) to = scene_.object_xy();
  scene_.set_object_pose(to.x(), to.y(), scene_.object_yaw_rad());
  scene_.set_stand_xy(stand);
  scene_.set_object_height_offset(-parameters_.object.stand_height_m);
}

}  // namespace activesense::sim
