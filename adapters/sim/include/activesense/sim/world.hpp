#pragma once
/// \file
/// The simulated robot world (issue #8): the scene, a holonomic base with odometry noise and
/// slip, the stereo head with speed-limited, delayed tilt and vergence motors and noisy encoders,
/// two 10x zoom lenses with motor speed and latency, a lift-like gripper, and the cameras' images
/// with pixel noise, blur, motion blur over the exposure, the room's light (lighting.hpp) and its
/// change, and auto-exposure. The head and lenses
/// the renderer uses differ from the nominal models the devices report by a calibration error
/// drawn per run (calibration_error.hpp). Time advances one frame period per step(); the task's
/// computer takes RobotParameters::processing_s per frame: its commands act that much later, and
/// the frames that arrive meanwhile are dropped. Everything is deterministic for a seed (no wall
/// clock). docs/sim.md describes the noise, latency, timing and calibration model.

#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "activesense/core/time.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/sim/calibration_error.hpp"
#include "activesense/sim/robot_body.hpp"
#include "activesense/sim/scene.hpp"

namespace activesense::sim {

/// The robot's mechanics and sensors. Angles in radians, lengths in metres, times in seconds.
struct RobotParameters {
  // Base.
  double max_speed_m_s = 0.3;
  double max_omega_rad_s = core::deg_to_rad(45.0);
  double max_acceleration_m_s2 = 0.6;
  double max_angular_acceleration_rad_s2 = core::deg_to_rad(120.0);
  double slip_sd = 0.03;          ///< per-run scale error of the true motion against the wheels' (fraction)
  double motion_noise_sd = 0.01;  ///< per-step noise of the true motion (fraction of the step)
  // Head on the base: the head frame's origin, and the head's geometry.
  Eigen::Vector3d head_in_base_m = Eigen::Vector3d(0.10, 0.0, 0.80);
  double baseline_m = 0.30;
  double head_speed_rad_s = core::deg_to_rad(90.0);
  double head_latency_s = 0.04;                      ///< from command to motion
  double encoder_noise_rad = core::deg_to_rad(0.02);  ///< sd of the joint readings
  // Lenses (for 640x480 sensors: 500..5000 px, a 10x zoom).
  int width = 640, height = 480;
  double wide_focal_px = 500.0;
  double zoom_ratio = 10.0;
  double lens_range = 1000.0;           ///< motor positions 0..lens_range
  double lens_speed_per_s = 400.0;      ///< motor units per second
  double lens_latency_s = 0.08;
  double calibrated_sigma_px = 0.5;     ///< the pixel noise the lens calibration states for the trackers
  // Gripper: jaws from the palm at gripper_palm_x_m forward to the mouth, closing across y.
  double gripper_mouth_x_m = 0.50;
  double gripper_palm_x_m = 0.35;
  double gripper_max_lateral_m = 0.025;   ///< the object's axis must be this close to the jaws' centre line
  double gripper_min_intrusion_m = 0.03;  ///< and at least this far inside the mouth
  double gripper_motion_s = 0.6;          ///< open or close
  double lift_motion_s = 1.0;             ///< lift or lower
  double lift_height_m = 0.10;
  // The task's computer (issue #19, item 4): the world time from a frame's instant until the
  // commands computed from it reach the devices (their own latencies come on top; a command acts
  // from the first frame at or after that time). The task then takes the first frame that
  // arrives: it sees every frames_per_estimate()-th frame. One frame period (the default) is a
  // pipelined computer that keeps up with the camera; 0.16 s gives the paper's robot's rate
  // (6.25 position estimates per second at 25 Hz); 0 is lock-step.
  double processing_s = 0.04;

  void validate() const;
};

/// The camera's auto-exposure (issue #19, item 3): after each image it renders, the camera moves
/// its gain toward the one that would make the image's mean grey level `target_grey`, in log
/// space with time constant `time_constant_s`, within [min_gain, max_gain]. The first image is
/// taken at the settled gain (the camera's control ran before the run). A time constant of 0 is
/// a fixed exposure: gain 1.
struct AutoExposure {
  double target_grey = 110.0;    ///< the mean grey level it drives the image to
  double time_constant_s = 0.3;  ///< of the control's first-order response; 0: a fixed exposure
  double min_gain = 0.25;        ///< the gain's range (exposure time and analogue gain together)
  double max_gain = 4.0;

  static AutoExposure fixed() { return {110.0, 0.0, 0.25, 4.0}; }
  void validate() const;
};

/// Image formation.
struct RenderParameters {
  double frame_period_s = 0.04;      ///< 25 Hz
  double noise_sd = 2.0;             ///< grey levels
  double blur_sigma_px = 0.6;        ///< optics; 0 disables
  double lighting_amplitude = 0.10;  ///< the light's gain varies by +-this over lighting_period_s
  double lighting_period_s = 30.0;
  /// The exposure ends at the frame's instant and lasts this long (at most a frame period): the
  /// head's and base's motion over it blur the image along the image motion of the point seen at
  /// the image centre. 0 is a still image.
  double exposure_s = 0.01;
  AutoExposure auto_exposure;
};

/// The whole world.
struct WorldParameters {
  ObjectParameters object;
  LightingParameters lighting;  ///< the room's light; LightingParameters::headlight() is the ideal
  RobotParameters robot;
  RenderParameters render;
  HeadCalibrationError head_error;  ///< the true head against the nominal one
  LensCalibrationError lens_error;  ///< the true lenses against their calibration tables
  BodyParameters body;              ///< the gripper in view, the stand and object in the way
  std::uint64_t seed = 1;
  hw::Pose2 robot_start{-2.5, 0.4, 0.0};  ///< the base's pose in the world at t = 0
  hw::Pose2 object_pose{0.0, 0.0, 0.0};   ///< the object's axis and yaw in the world
};

/// Where a camera renders the turntable views for training the pose classifier: the object at
/// `distance_m` (horizontally, from the camera to the axis) seen at focal length `focal_px`
/// from height `camera_height_m`, fixated on its centre.
struct TurntableView {
  double distance_m = 1.0;
  double focal_px = 1500.0;
  double camera_height_m = 0.80;
};

/// Ground truth for evaluation only (the algorithms never see it), like the paper's
/// calibration pattern.
struct GroundTruth {
  core::Stamp stamp;
  hw::Pose2 robot;                  ///< the base in the world
  Eigen::Vector3d object_world;     ///< the object's centre in the world
  Eigen::Vector3d object_in_head;   ///< the object's centre in the head frame
  double object_pose_rad = 0.0;     ///< the object's rotation relative to the line of sight from the head
  double gripper_pose_rad = 0.0;    ///< the object's rotation relative to the base's heading
  double grip_angle_error_rad = 0.0;  ///< from gripper_pose_rad to the nearest grip pose (signed)
  geometry::HeadJointState<double> joints;  ///< true joint angles
  std::array<double, 2> focal_px{};         ///< true focal lengths, left and right
  /// The true cameras (true head at the true joints, true intrinsics), left and right, in the
  /// head frame, and their radial distortion (LensCalibrationError).
  std::array<geometry::CameraView<double>, 2> cameras{};
  std::array<double, 2> distortion_k1{};
  /// The auto-exposure's gain, left and right: the one the camera's next image is taken at (1
  /// before its first image, which is taken at the settled gain).
  std::array<double, 2> exposure_gain{};
  bool holding = false;
  double grip_position_m = 0.0;  ///< how far the object's axis is inside the gripper's mouth
  /// The robot met the stand or the standing object faster than BodyParameters::knock_over_speed_m_s
  /// and the object fell off the stand (it lies on the floor beyond it, drawn upright; the
  /// gripper cannot hold it there).
  bool knocked_over = false;
  std::uint64_t blocked_steps = 0;  ///< the steps in which the stand or the object stopped the base
};

/// The simulated world. Not thread-safe; one World per thread (runs are independent).
class World {
 public:
  explicit World(const WorldParameters& parameters);

  const WorldParameters& parameters() const { return parameters_; }
  const Scene& scene() const { return scene_; }

  // Time.
  core::Stamp now() const { return core::Stamp(std::int64_t(frame_) * period_ns_); }
  std::uint64_t frame() const { return frame_; }
  /// Advances the world by one frame period.
  void step();
  /// The task sees every this many frames: max(1, ceil(processing_s / frame_period_s)).
  int frames_per_estimate() const { return frames_per_estimate_; }

  /// The image of one camera at the current frame (rendered on first request).
  const cv::Mat& image(geometry::Side side);

  // The nominal models the devices report (the robot's calibration, not the truth).
  const geometry::StereoHead<double>& head_model() const { return head_; }
  const geometry::ZoomLensModel<double>& lens_model(geometry::Side side) const {
    return lenses_[index(side)].calibration;
  }

  // Head.
  void command_head(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds);
  hw::HeadState head_reading();
  // Lenses.
  void command_lens(geometry::Side side, double position);
  double lens_position(geometry::Side side) const { return lens_position_[index(side)]; }
  bool lens_moving(geometry::Side side) const;
  // Base.
  void command_base_velocity(const hw::BaseVelocity& velocity);
  void stop_base();
  hw::Odometry odometry() const;
  // Gripper.
  enum class GripperAction { open, close, lift, lower };
  void command_gripper(GripperAction action);
  hw::GripperState gripper_state() const;
  /// Each jaw's inner face from the gripper's centre line: open, closed on nothing, or closed
  /// 1 mm off the object between them.
  double jaw_half_gap_m() const { return jaw_half_gap_m_; }

  /// A turntable view of the object at `pose_rad` (its rotation relative to the line of sight),
  /// with the world's noise and blur: the training images of the pose classifier.
  cv::Mat turntable(double pose_rad, const TurntableView& view, double gain = 1.0);
  /// The camera of that view.
  WorldCamera turntable_camera(double pose_rad, const TurntableView& view) const;
  /// Which pixels of `box` in that view show the object (255) and which not (0).
  cv::Mat turntable_mask(double pose_rad, const TurntableView& view, const cv::Rect& box) const;

  GroundTruth truth() const;
  /// What pixel `px` of `side`'s image shows now (ground truth, like truth()): the first surface
  /// along the true camera's ray through it (Scene::trace, the gripper among the surfaces), its
  /// point and normal in the head frame (GroundTruth::object_in_head's).
  Hit seen_at(geometry::Side side, const Eigen::Vector2d& px) const;

  /// The gripper's palm and jaws in the world frame as they are now (BodyParameters): open,
  /// closed on the object or on nothing, lowered or lifted.
  std::vector<BodyBox> gripper_bodies() const;

 private:
  // What the robot at `pose` meets, bits of: the stand (the base's footprint), the object
  // standing on it (the gripper's boxes); 0 when collisions are off or nothing is in the way.
  enum Contact : unsigned { meets_stand = 1u, meets_object = 2u };
  unsigned contact(const hw::Pose2& pose) const;
  // The contacts that stop a step from `from` to `to`: the new ones, and the kept ones whose
  // obstacle the step does not move away from.
  unsigned blocking(const hw::Pose2& from, const hw::Pose2& to) const;
  std::vector<BodyBox> gripper_bodies(const hw::Pose2& pose) const;
  std::vector<BodyBox> bodies_in_view() const;  // the gripper's boxes when bodies are visible, else none
  bool object_on_stand() const;
  double closing_half_gap() const;  // where the jaws stop when they close now
  void knock_over(const Eigen::Vector2d& push);
  static int index(geometry::Side side) { return side == geometry::Side::left ? 0 : 1; }
  WorldCamera camera(geometry::Side side) const;
  WorldCamera camera(geometry::Side side, const hw::Pose2& base, const geometry::HeadJointState<double>& joints) const;
  void motion_blur(geometry::Side side, cv::Mat& image) const;
  void finish_image(cv::Mat& image);
  void adjust_exposure(int i, const cv::Mat& image, double fraction);
  void step_base(double dt);
  void step_head(double dt);
  void step_lenses(double dt);
  void step_gripper();
  Eigen::Isometry3d world_from_base() const;
  Eigen::Isometry3d world_from_head() const;
  double lighting_gain() const;
  double distortion_k1(int i) const;

  WorldParameters parameters_;
  Scene scene_;
  std::mt19937_64 rng_;
  geometry::StereoHead<double> head_;  // nominal
  TrueHead true_head_;
  std::array<LensDraw, 2> lenses_;
  std::int64_t period_ns_, processing_ns_;
  int frames_per_estimate_ = 1;
  std::uint64_t frame_ = 0;
  std::vector<std::int8_t> noise_;  // a pool of pixel noise, read from a random offset per image
  std::array<cv::Mat, 2> images_;
  std::array<std::uint64_t, 2> rendered_frame_{{~0ull, ~0ull}};
  std::array<double, 2> exposure_gain_{{1.0, 1.0}};

  // Base: true pose in the world (and at the previous frame), odometry pose, velocity, and the
  // velocity commands on their way (applied at apply_ns).
  struct BaseGoal { std::int64_t apply_ns; hw::BaseVelocity velocity; };
  hw::Pose2 pose_, previous_pose_, odometry_;
  hw::BaseVelocity velocity_, commanded_velocity_;
  std::deque<BaseGoal> base_goals_;
  double slip_scale_ = 1.0;

  // Head and lenses: true states and delayed goals.
  struct HeadGoal { std::int64_t apply_ns; geometry::HeadJointState<double> goal; hw::HeadSpeeds speeds; };
  struct LensGoal { std::int64_t apply_ns; double position; };
  geometry::HeadJointState<double> joints_, previous_joints_, joint_goal_;
  hw::HeadSpeeds joint_speeds_;
  std::deque<HeadGoal> head_goals_;
  std::array<double, 2> lens_position_{}, lens_goal_{};
  std::array<std::deque<LensGoal>, 2> lens_goals_;

  // Gripper, and the bodies' contacts.
  bool closed_ = false, lifted_ = false, holding_ = false, knocked_over_ = false;
  double gripper_lift_m_ = 0.0;  // the jaws above their lowered height
  double jaw_half_gap_m_ = 0.0;  // each jaw's inner face from the centre line (set at each close and open)
  std::uint64_t blocked_steps_ = 0;
  std::int64_t gripper_busy_until_ns_ = 0;
  GripperAction pending_ = GripperAction::open;
  bool pending_valid_ = false;
  Eigen::Vector3d held_in_base_ = Eigen::Vector3d::Zero();
  double held_yaw_in_base_ = 0.0;
};

}  // namespace activesense::sim
