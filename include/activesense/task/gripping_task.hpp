#pragma once
/// \file
/// The gripping task of the paper (section 2.3, Fig. 6) as explicit phases, and the grip-training
/// session of section 3.1 on the same machinery. One call of step() handles one stereo frame:
/// track the target (both cameras, EKF), plan the zoom (eq. (5), with the classifier weight of
/// eq. (16) while classifying, or a fixed zoom), keep the gaze, and act for the current phase.
///
/// Phases, with their entry and exit conditions (docs/task.md):
///   select_target  the selector names the target's region in the left image; the right region
///                  is found by normalised cross-correlation; trackers and EKF start -> approach
///   approach       turn toward the target and drive until the head-to-axis distance (the EKF's
///                  depth plus the object's nominal radius) is classification_distance_m, facing
///                  it within 1 degree -> classify; the first time it faces the target within 1
///                  degree, if measure_pause_s > 0 -> measure
///   measure        the base stands for measure_pause_s while the distance estimate is averaged
///                  (the paper's 10 s pause, section 3.2) -> approach
///   classify       the base stands; the left lens goes to classifier_focal_px (w_c of eq. (16));
///                  once there and still, the left image region around the target is classified
///                  -> plan_grip (training: -> explore)
///   plan_grip      the policy's action for the pose relative to the base's heading -> circle
///   circle         move on the circle around the target by the action, facing it -> locate
///                  (training: -> rate)
///   locate         the base stands; as in classify, the left lens at classifier_focal_px and the
///                  classifier's search find the object's centre; the tracker is re-centred there
///                  (the template has slid over the turning surface while circling) -> final_approach
///   final_approach drive until the target's surface is grip_surface_x_m ahead of the base centre,
///                  centred on it -> grip
///   grip           close the gripper; holding -> lift, not holding -> failed
///   explore, rate  (training) a random action, then the judge's rating -> approach, or done after
///                  training_trials
///   lift, back_off, place   lift, back off, lower to the floor, open -> done
/// Losing the target (no tracker update for lost_after_frames frames) before grip fails the run
/// and records the phase. A device fault fails the run; the base is always stopped at the end.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/grip/exploration.hpp"
#include "activesense/grip/monte_carlo.hpp"
#include "activesense/grip/policy.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/stereo_target_tracker.hpp"
#include "activesense/zoom/planner.hpp"

namespace activesense::task {

enum class Phase { select_target, approach, measure, classify, plan_grip, circle, locate, final_approach, grip, lift,
                   back_off, place, explore, rate, done, failed };

inline const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::select_target: return "select_target";
    case Phase::approach: return "approach";
    case Phase::measure: return "measure";
    case Phase::classify: return "classify";
    case Phase::plan_grip: return "plan_grip";
    case Phase::circle: return "circle";
    case Phase::locate: return "locate";
    case Phase::final_approach: return "final_approach";
    case Phase::grip: return "grip";
    case Phase::lift: return "lift";
    case Phase::back_off: return "back_off";
    case Phase::place: return "place";
    case Phase::explore: return "explore";
    case Phase::rate: return "rate";
    case Phase::done: return "done";
    case Phase::failed: return "failed";
  }
  return "unknown";
}

/// Before classification a loss is "early", after it "late" (the paper's counts).
inline bool early_phase(Phase phase) {
  return phase == Phase::select_target || phase == Phase::approach || phase == Phase::measure ||
         phase == Phase::classify;
}

/// The devices the task drives. The rig holds the cameras, lenses and head.
struct TaskDevices {
  hw::StereoRig& rig;
  hw::Base& base;
  hw::Gripper& gripper;
};

/// Parameters of the task. Lengths in metres, angles in radians, times in seconds.
struct GrippingTaskParameters {
  StereoTrackerParameters tracking;
  Eigen::Vector3d head_in_base_m = Eigen::Vector3d(0.10, 0.0, 0.80);  ///< the head frame's origin on the base
  double object_radius_m = 0.04;            ///< from the tracked surface to the object's axis, nominal
  double classification_distance_m = 1.0;   ///< head to axis, horizontally (the classifier's training distance)
  double classifier_focal_px = 1000.0;      ///< the left focal length the classifier was trained at
  double grip_surface_x_m = 0.38;           ///< the tracked surface's x in the base frame when gripping
  double back_off_m = 0.5;
  bool zoom_planning = true;                ///< eq. (5) every frame; otherwise fixed_focal_px
  double fixed_focal_px = 1000.0;
  double template_footprint_m = 0.07;       ///< the template must cover at least this much of the target
  zoom::ZoomPlannerParameters<double> planner;
  double max_speed_m_s = 0.25;
  double max_omega_rad_s = 0.6;
  double phase_timeout_s = 60.0;            ///< a phase that takes longer fails the run
  std::chrono::nanoseconds device_timeout = std::chrono::milliseconds(200);
  int training_trials = 0;                  ///< > 0: the grip-training session instead of a grip
  int classify_search_px = 48;              ///< the classified region is searched +-this (x), +-half (y)
  int recentre_every_frames = 8;            ///< while circling, the tracked point goes back to the front
  double measure_pause_s = 0.0;             ///< > 0: the measure phase (the paper's distance measurement)
  double locate_tolerance_rad = 0.5;        ///< locate: the pose seen vs the one expected after circling
  int min_template_px = 16;                 ///< the template shrinks to cover template_footprint_m, not below this

  GrippingTaskParameters() {
    tracking.template_px = 48;
    planner.max_position_step = 400.0 * 0.04;  // the lenses' speed per 25 Hz frame
    planner.min_visibility = 0.99;
    planner.template_half_size_px = 16.0;
    planner.grid_size = 16;
  }
};

/// The operator's choice of target: its region in the left image of the first frame.
using TargetSelector = std::function<std::optional<cv::Rect2d>(const hw::StereoFrame&)>;

/// The judge of a grip-training trial: a rating 0..10, or none to stop the session.
using Judge = std::function<std::optional<int>()>;

/// One frame of the run, for progress reports and pictures.
struct FrameRecord {
  core::Stamp stamp;
  Phase phase = Phase::select_target;
  TargetStatus target = TargetStatus::not_initialised;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< head frame
  double position_sd_m = 0.0;                           ///< sqrt(trace P_position)
  double distance_m = 0.0;                              ///< head to axis, horizontally
  double focal_left_px = 0.0, focal_right_px = 0.0;
  hw::Pose2 odometry;
  std::array<Eigen::Vector2d, 2> image_position{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<bool, 2> tracking{false, false};
  int template_px = 0;
};

/// A phase's span.
struct PhaseSpan {
  Phase phase;
  core::Stamp start, end;
};

/// The outcome of a run.
struct TaskReport {
  bool success = false;
  Phase last_phase = Phase::select_target;
  std::string failure;              ///< why it failed (empty on success)
  bool target_lost = false;
  Phase lost_in = Phase::select_target;
  std::vector<PhaseSpan> phases;
  classify::Classification classification;
  double classified_pose_rad = std::numeric_limits<double>::quiet_NaN();  ///< relative to the base's heading
  int object_class = -1;
  double planned_action_rad = std::numeric_limits<double>::quiet_NaN();   ///< the policy's, in [0, 2 pi)
  double circled_rad = std::numeric_limits<double>::quiet_NaN();          ///< travelled around the target
  double measured_distance_m = std::numeric_limits<double>::quiet_NaN();  ///< mean over the measure phase
  int measured_frames = 0;
  double located_pose_rad = std::numeric_limits<double>::quiet_NaN();     ///< the classifier's pose in locate
  hw::GripperState gripper;
  std::vector<grip::GripStep<double>> training;  ///< the training session's trials
  int frames = 0;
};

/// The gripping task on any devices. Holds references to the devices, the classifier and the
/// policy: they must outlive the task. Not thread-safe.
class GrippingTask {
 public:
  GrippingTask(TaskDevices devices, const classify::PoseClassifier& classifier,
               std::optional<grip::GripPolicy<double>> policy, TargetSelector selector,
               GrippingTaskParameters parameters = {})
      : devices_(devices), classifier_(classifier), policy_(std::move(policy)), selector_(std::move(selector)),
        parameters_(std::move(parameters)), tracker_(parameters_.tracking),
        gaze_(devices.rig.head().geometry()),
        planner_(devices.rig.head().geometry(), devices.rig.left_lens().calibration(),
                 devices.rig.right_lens().calibration(), parameters_.planner) {
    core::require(parameters_.training_trials > 0 || policy_.has_value(), "policy", 0,
                  "is needed unless the task runs a training session");
    core::require_positive("classification_distance_m", parameters_.classification_distance_m);
    core::require_positive("phase_timeout_s", parameters_.phase_timeout_s);
    core::require(parameters_.min_template_px >= 8 && parameters_.min_template_px <= parameters_.tracking.template_px,
                  "min_template_px", parameters_.min_template_px, "must be in [8, tracking.template_px]");
    core::require(parameters_.measure_pause_s >= 0.0, "measure_pause_s", parameters_.measure_pause_s,
                  "must not be negative");
  }

  /// For the training session: the judge and the exploration's generator.
  void set_training(Judge judge, std::uint64_t seed) {
    judge_ = std::move(judge);
    rng_.seed(seed);
  }

  /// Called after every frame.
  std::function<void(const FrameRecord&, const hw::StereoFrame&)> on_frame;

  Phase phase() const { return phase_; }
  const TaskReport& report() const { return report_; }
  /// The target's trackers and EKF (its state and covariance, for publishing the estimate).
  const StereoTargetTracker& tracker() const { return tracker_; }

  /// Runs until done or failed (or max_frames); the base is stopped at the end.
  const TaskReport& run(int max_frames = 100000) {
    while (phase_ != Phase::done && phase_ != Phase::failed && report_.frames < max_frames) step();
    if (phase_ != Phase::done && phase_ != Phase::failed) fail("the run exceeded max_frames");
    devices_.base.stop();
    return report_;
  }

  /// One frame. Returns false once the run has ended.
  bool step() {
    if (phase_ == Phase::done || phase_ == Phase::failed) return false;
    hw::StereoFrame frame;
    const hw::DeviceStatus grabbed = devices_.rig.grab(frame, parameters_.device_timeout);
    if (grabbed != hw::DeviceStatus::ok) return fail(std::string("camera: ") + hw::to_string(grabbed));
    ++report_.frames;
    hw::Odometry odometry;
    const hw::DeviceStatus read = devices_.base.read_odometry(odometry, hw::ReadingTime::at(frame.stamp), parameters_.device_timeout);
    if (read != hw::DeviceStatus::ok) return fail(std::string("base odometry: ") + hw::to_string(read));
    if (!phase_started_) {
      phase_start_ = frame.stamp;
      phase_started_ = true;
    }
    if (core::seconds_between(phase_start_, frame.stamp) > parameters_.phase_timeout_s) {
      return fail(std::string("phase ") + to_string(phase_) + " timed out");
    }

    FrameRecord record;
    if (phase_ == Phase::select_target) {
      if (!select(frame)) return fail("no target selected, or it cannot be tracked");
      last_odometry_ = odometry.pose;
      enter(Phase::approach, frame.stamp);
    } else {
      // The base's motion since the last frame, into the head frame, then the tracking.
      tracker_.apply_ego_motion(head_motion(last_odometry_, odometry.pose));
      last_odometry_ = odometry.pose;
      observation_ = tracker_.update(frame, devices_.rig.head().geometry());
      if (observation_.status == TargetStatus::lost && tracking_matters()) {
        report_.target_lost = true;
        report_.lost_in = phase_;
        return fail(std::string("target lost in ") + to_string(phase_));
      }
    }
    const Eigen::Vector3d target = tracker_.filter().state().head<3>();
    // The templates cover at most template_footprint_m of the target (less texture of the
    // background), at least min_template_px, at most tracking.template_px.
    const double focal = std::min(frame.left_lens.intrinsics.fx, frame.right_lens.intrinsics.fx);
    const double fitting = parameters_.template_footprint_m * focal / std::max(0.05, target.norm());
    tracker_.set_template_px(int(std::clamp(std::lround(fitting), long(parameters_.min_template_px),
                                            long(parameters_.tracking.template_px))));
    if (!command_gaze_and_zoom(frame, target)) return false;
    act(frame, odometry, target);

    record.stamp = frame.stamp;
    record.phase = phase_;
    record.target = observation_.status;
    record.position = target;
    record.position_sd_m = std::sqrt(tracker_.filter().covariance().topLeftCorner<3, 3>().trace());
    record.distance_m = axis_distance(target);
    record.focal_left_px = frame.left_lens.intrinsics.fx;
    record.focal_right_px = frame.right_lens.intrinsics.fx;
    record.odometry = odometry.pose;
    for (int i = 0; i < 2; ++i) {
      record.image_position[std::size_t(i)] = observation_.tracks[std::size_t(i)].position;
      record.tracking[std::size_t(i)] = observation_.tracks[std::size_t(i)].status == vision::TrackStatus::tracking;
    }
    record.template_px = tracker_.parameters().template_px;
    if (on_frame) on_frame(record, frame);
    return phase_ != Phase::done && phase_ != Phase::failed;
  }

 private:
  // ------------------------------------------------------------ phases

  bool select(const hw::StereoFrame& frame) {
    const auto left = selector_ ? selector_(frame) : std::nullopt;
    if (!left) return false;
    const auto right = find_in_right(frame, *left);
    if (!right) return false;
    return tracker_.initialise(frame, devices_.rig.head().geometry(), *left, *right);
  }

  // The left region's best match in the right image by normalised cross-correlation.
  std::optional<cv::Rect2d> find_in_right(const hw::StereoFrame& frame, const cv::Rect2d& left) const {
    const cv::Rect box = cv::Rect(left) & cv::Rect(0, 0, frame.left.cols, frame.left.rows);
    if (box.width < 8 || box.height < 8) return std::nullopt;
    cv::Mat score;
    cv::matchTemplate(frame.right, frame.left(box), score, cv::TM_CCOEFF_NORMED);
    double best = 0.0;
    cv::Point at;
    cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
    if (!(best >= 0.6)) return std::nullopt;
    return cv::Rect2d(at.x + (left.x - box.x), at.y + (left.y - box.y), left.width, left.height);
  }

  void act(const hw::StereoFrame& frame, const hw::Odometry& odometry, const Eigen::Vector3d& target) {
    const Eigen::Vector3d in_base = target + parameters_.head_in_base_m;
    const double bearing = std::atan2(in_base.y(), in_base.x());
    const auto t = parameters_.device_timeout;
    // Driving on a belief that no stereo measurement holds in depth would drift: the base waits
    // (one camera constrains only the direction) until both cameras see the target again.
    const bool moving_phase = phase_ == Phase::approach || phase_ == Phase::circle || phase_ == Phase::final_approach;
    if (moving_phase && observation_.status != TargetStatus::stereo) {
      command(devices_.base.command_velocity({0.0, 0.0, 0.0}, t), "base");
      return;
    }
    switch (phase_) {
      case Phase::approach: {
        const double error = axis_distance(target) - parameters_.classification_distance_m;
        const double omega = std::clamp(2.0 * bearing, -parameters_.max_omega_rad_s, parameters_.max_omega_rad_s);
        const double forward = std::abs(bearing) < core::deg_to_rad(15.0)
                                   ? std::clamp(0.8 * error, -parameters_.max_speed_m_s, parameters_.max_speed_m_s)
                                   : 0.0;
        const bool facing = std::abs(bearing) < core::deg_to_rad(1.0);
        if (facing && !measured_ && parameters_.measure_pause_s > 0.0) {
          measured_ = true;
          stop_and_enter(Phase::measure, frame.stamp);
        } else if (std::abs(error) < 0.02 && facing) {
          stop_and_enter(Phase::classify, frame.stamp);
        } else {
          command(devices_.base.command_velocity({forward, 0.0, omega}, t), "base");
        }
        break;
      }
      case Phase::measure:
        command(devices_.base.command_velocity({0.0, 0.0, 0.0}, t), "base");
        measured_sum_m_ += axis_distance(target);
        report_.measured_frames += 1;
        if (core::seconds_between(phase_start_, frame.stamp) >= parameters_.measure_pause_s) {
          report_.measured_distance_m = measured_sum_m_ / report_.measured_frames;
          enter(Phase::approach, frame.stamp);
        }
        break;
      case Phase::classify:
      case Phase::locate: classify_when_ready(frame, target); break;
      case Phase::plan_grip: {
        const auto decision = policy_->decide({report_.object_class, report_.classified_pose_rad});
        if (!decision.ok()) {
          fail("the grip policy has no action for this class and pose");
          break;
        }
        report_.planned_action_rad = decision.action_rad;
        start_circle(core::wrap_pi(decision.action_rad), odometry.pose.yaw_rad, bearing);
        enter(Phase::circle, frame.stamp);
        break;
      }
      case Phase::explore: {
        // Section 3.1: a random movement around the object.
        const double action = core::wrap_two_pi(grip::uniform_action<double>(rng_));
        training_action_ = action;
        report_.planned_action_rad = action;
        start_circle(core::wrap_pi(action), odometry.pose.yaw_rad, bearing);
        enter(Phase::circle, frame.stamp);
        break;
      }
      case Phase::circle: circle_step(frame, odometry, target, bearing); break;
      case Phase::rate: {
        const auto rating = judge_ ? judge_() : std::nullopt;
        if (!rating) {
          enter(Phase::done, frame.stamp);
          break;
        }
        report_.training.push_back({report_.object_class, report_.classified_pose_rad, training_action_, double(*rating)});
        if (int(report_.training.size()) >= parameters_.training_trials) {
          report_.success = true;
          enter(Phase::done, frame.stamp);
        } else {
          enter(Phase::approach, frame.stamp);  // back to the classification distance, facing it
        }
        break;
      }
      case Phase::final_approach: {
        const double surface_x = in_base.x();
        const double ex = surface_x - parameters_.grip_surface_x_m, ey = in_base.y();
        if (std::abs(ex) < 0.004 && std::abs(ey) < 0.004) {
          stop_and_enter(Phase::grip, frame.stamp);
          command(devices_.gripper.close(t), "gripper");
          break;
        }
        const double lateral = std::atan2(in_base.y(), std::max(0.05, surface_x));
        command(devices_.base.command_velocity(
                    {std::clamp(1.6 * ex, -0.2, 0.2), std::clamp(1.2 * ey, -0.06, 0.06),
                     std::clamp(0.5 * lateral, -0.2, 0.2)},
                    t),
                "base");
        break;
      }
      case Phase::grip:
      case Phase::lift:
      case Phase::place: gripper_step(frame); break;
      case Phase::back_off:
        if (!odometry.moving && core::seconds_between(phase_start_, frame.stamp) > 0.2) {
          command(devices_.gripper.lower(t), "gripper");
          enter(Phase::place, frame.stamp);
          place_opened_ = false;
        }
        break;
      default: break;
    }
  }

  void classify_when_ready(const hw::StereoFrame& frame, const Eigen::Vector3d& target) {
    const double f = frame.left_lens.intrinsics.fx;
    if (frame.left_lens.moving || std::abs(f - parameters_.classifier_focal_px) > 0.01 * parameters_.classifier_focal_px) {
      return;  // the zoom planner, weighted by w_c, brings the left lens there
    }
    const auto cameras = frame.cameras(devices_.rig.head().geometry());
    const Eigen::Vector3d axis = target + parameters_.object_radius_m * horizontal_unit(target);
    const auto p = geometry::project(cameras.left, axis);
    if (!p.ok()) return;
    // The tracked point need not be the object's centre: the template slides over the surface
    // as the robot circles. The region is searched over shifts around it, coarse to fine, and
    // the best-scoring one is kept; its centre is where the object's centre is seen.
    const cv::Size size = classifier_.region_size();
    const auto classify_at = [&](const Eigen::Vector2d& centre) {
      const cv::Rect box(int(std::lround(centre.x() - 0.5 * (size.width - 1))),
                         int(std::lround(centre.y() - 0.5 * (size.height - 1))), size.width, size.height);
      const cv::Rect inside = box & cv::Rect(0, 0, frame.left.cols, frame.left.rows);
      if (inside.area() == 0) return classify::Classification{};
      cv::Mat region;
      cv::copyMakeBorder(frame.left(inside), region, inside.y - box.y, box.y + box.height - inside.y - inside.height,
                         inside.x - box.x, box.x + box.width - inside.x - inside.width, cv::BORDER_REPLICATE);
      return classifier_.classify(region);
    };
    classify::Classification best;
    Eigen::Vector2d best_centre = p.pixel;
    const auto search = [&](const Eigen::Vector2d around, int reach_x, int step) {
      for (int dy = -reach_x / 2; dy <= reach_x / 2; dy += step) {
        for (int dx = -reach_x; dx <= reach_x; dx += step) {
          const Eigen::Vector2d centre = around + Eigen::Vector2d(dx, dy);
          auto c = classify_at(centre);
          if ((c.ok() && (!best.ok() || c.best().score > best.best().score)) || (!c.ok() && !best.ok())) {
            best = std::move(c);
            best_centre = centre;
          }
        }
      }
    };
    const int reach = parameters_.classify_search_px, coarse = std::max(1, reach / 4);
    search(p.pixel, reach, coarse);
    if (coarse > 1) search(best_centre, coarse, std::max(1, coarse / 4));
    if (!best.ok()) {
      if (phase_ == Phase::classify) report_.classification = best;
      fail(std::string(phase_ == Phase::classify ? "classification: " : "locating the object: ") +
           classify::to_string(best.status));
      return;
    }
    // The object's centre is on the viewing ray through the best region's centre, at the
    // estimate's range. The classifier's pose is relative to the left camera's line of sight;
    // the grip policy wants it relative to the base's heading.
    const Eigen::Vector3d c = cameras.left.centre();
    const Eigen::Vector3d seen_axis = c + (axis - c).norm() * cameras.left.viewing_ray(best_centre);
    const double sight = std::atan2(seen_axis.y() - c.y(), seen_axis.x() - c.x());
    const double pose = core::wrap_two_pi(best.best().pose_rad + sight);
    // After circling, the object must look as the classified pose and the circle predict
    // (within locate_tolerance_rad); otherwise the best region is not the object, and the
    // tracking is left as it is.
    const bool trusted = phase_ == Phase::classify ||
                         std::abs(core::wrap_pi(pose - (report_.classified_pose_rad - report_.circled_rad))) <=
                             parameters_.locate_tolerance_rad;
    if (trusted) {
      // The tracked point goes back to the object's front there.
      tracker_.recentre(frame, devices_.rig.head().geometry(),
                        seen_axis - parameters_.object_radius_m * horizontal_unit(seen_axis));
    }
    if (phase_ == Phase::locate) {
      report_.located_pose_rad = pose;
      enter(Phase::final_approach, frame.stamp);
      return;
    }
    report_.object_class = best.best().object_class;
    report_.classified_pose_rad = pose;
    report_.classification = std::move(best);
    enter(parameters_.training_trials > 0 ? Phase::explore : Phase::plan_grip, frame.stamp);
  }

  void start_circle(double angle_rad, double yaw_rad, double bearing_rad) {
    // Moving counter-clockwise around the object by alpha changes the pose by -alpha.
    circle_angle_ = -angle_rad;
    circle_yaw0_ = yaw_rad;
    circle_bearing0_ = bearing_rad;
    circle_radius_ = std::hypot((tracker_.filter().state().head<3>() + parameters_.head_in_base_m).x(),
                                (tracker_.filter().state().head<3>() + parameters_.head_in_base_m).y());
  }

  void circle_step(const hw::StereoFrame& frame, const hw::Odometry& odometry, const Eigen::Vector3d& target,
                   double bearing) {
    const Eigen::Vector3d in_base = target + parameters_.head_in_base_m;
    const double travelled = core::wrap_pi(odometry.pose.yaw_rad - circle_yaw0_) + (bearing - circle_bearing0_);
    const double remaining = circle_angle_ - travelled;
    if (std::abs(remaining) < core::deg_to_rad(0.5)) {
      report_.circled_rad = travelled;
      if (parameters_.training_trials > 0) {
        stop_and_enter(Phase::rate, frame.stamp);
      } else {
        stop_and_enter(Phase::locate, frame.stamp);
      }
      return;
    }
    // The tracked surface point turns away as the robot circles the object: every few frames it
    // is moved back to the object's front, the axis being the point plus the nominal radius.
    if (++circle_frames_ % parameters_.recentre_every_frames == 0) {
      const double r = parameters_.object_radius_m;
      const Eigen::Vector3d axis = target + r * horizontal_unit(target);
      tracker_.recentre(frame, devices_.rig.head().geometry(), axis - r * horizontal_unit(axis));
    }
    const double radius = std::hypot(in_base.x(), in_base.y());
    const double speed = std::clamp(1.5 * remaining * circle_radius_, -parameters_.max_speed_m_s, parameters_.max_speed_m_s);
    // Counter-clockwise around the object: to the right (-y) while turning left.
    const double vy = -speed;
    const double omega = speed / std::max(0.2, circle_radius_) + 1.5 * bearing;
    const double vx = std::clamp(1.0 * (radius - circle_radius_), -0.1, 0.1);
    command(devices_.base.command_velocity({vx, vy, std::clamp(omega, -parameters_.max_omega_rad_s, parameters_.max_omega_rad_s)},
                                           parameters_.device_timeout),
            "base");
  }

  void gripper_step(const hw::StereoFrame& frame) {
    hw::GripperState state;
    const auto t = parameters_.device_timeout;
    if (!command(devices_.gripper.read_state(state, hw::ReadingTime::latest(), t), "gripper") || state.busy) return;
    report_.gripper = state;
    switch (phase_) {
      case Phase::grip:
        if (!state.holding) {
          fail("the gripper closed without holding the object");
          return;
        }
        command(devices_.gripper.lift(t), "gripper");
        enter(Phase::lift, frame.stamp);
        break;
      case Phase::lift:
        command(devices_.base.move_relative({-parameters_.back_off_m, 0.0, 0.0}, t), "base");
        enter(Phase::back_off, frame.stamp);
        break;
      case Phase::place:
        if (!place_opened_) {
          command(devices_.gripper.open(t), "gripper");
          place_opened_ = true;
        } else {
          report_.success = true;
          enter(Phase::done, frame.stamp);
        }
        break;
      default: break;
    }
  }

  // ------------------------------------------------------------ per frame

  bool command_gaze_and_zoom(const hw::StereoFrame& frame, const Eigen::Vector3d& target) {
    if (!tracker_.initialised()) return true;
    const auto t = parameters_.device_timeout;
    if (const auto goal = gaze_.goal(target)) {
      if (!command(devices_.rig.head().command(*goal, {}, t), "head")) return false;
    }
    double left = 0.0, right = 0.0;
    const auto& lens_l = devices_.rig.left_lens().calibration();
    const auto& lens_r = devices_.rig.right_lens().calibration();
    if (parameters_.zoom_planning) {
      // Eq. (5) on the belief predicted to the next frame; w_c of eq. (16) while classifying.
      const auto predicted = tracker_.predicted(frame.stamp + std::chrono::milliseconds(40));
      zoom::ZoomPlanningInput<double> in;
      in.position = predicted.state().head<3>();
      in.position_covariance = predicted.covariance().topLeftCorner<3, 3>();
      in.joints = frame.joints;
      in.left_position = frame.left_lens.position;
      in.right_position = frame.right_lens.position;
      if (classifier_zoom()) {
        in.classifier.pending = true;
        in.classifier.preferred_left_position = lens_l.focal_to_position(parameters_.classifier_focal_px);
        in.classifier.tolerance = 1.0;
      }
      const auto decision = planner_.plan(in);
      left = frame.left_lens.position;
      right = frame.right_lens.position;
      if (decision.ok() || decision.status == zoom::ZoomStatus::below_visibility_floor) {
        left = decision.left_position;
        right = decision.right_position;
      }
      // The lens speed limit can keep every reachable candidate outside w_c's tolerance; the left
      // lens is then driven to the classifier's zoom directly, the planner choosing the right one.
      if (classifier_zoom()) left = in.classifier.preferred_left_position;
      // A template that covers too little of the target holds too little texture to track:
      // the focal length is capped so that template_px spans template_footprint_m.
      const double depth = std::max(0.05, target.norm());
      const double cap = parameters_.tracking.template_px * depth / parameters_.template_footprint_m;
      if (!classifier_zoom()) left = std::min(left, lens_l.focal_to_position(cap));
      right = std::min(right, lens_r.focal_to_position(cap));
    } else {
      const double f = classifier_zoom() ? parameters_.classifier_focal_px : parameters_.fixed_focal_px;
      left = lens_l.focal_to_position(f);
      right = lens_r.focal_to_position(parameters_.fixed_focal_px);
    }
    if (std::abs(left - frame.left_lens.position) > 0.5 &&
        !command(devices_.rig.left_lens().command_position(left, t), "left lens")) {
      return false;
    }
    if (std::abs(right - frame.right_lens.position) > 0.5 &&
        !command(devices_.rig.right_lens().command_position(right, t), "right lens")) {
      return false;
    }
    return true;
  }

  // The head's motion between two odometry poses: new_head_from_old.
  Eigen::Isometry3d head_motion(const hw::Pose2& before, const hw::Pose2& after) const {
    const auto iso = [](const hw::Pose2& p) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
      t.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      return t;
    };
    Eigen::Isometry3d base_from_head = Eigen::Isometry3d::Identity();
    base_from_head.translation() = parameters_.head_in_base_m;
    return base_from_head.inverse() * iso(after).inverse() * iso(before) * base_from_head;
  }

  static Eigen::Vector3d horizontal_unit(const Eigen::Vector3d& p) {
    const double n = std::hypot(p.x(), p.y());
    return n > 1e-9 ? Eigen::Vector3d(p.x() / n, p.y() / n, 0.0) : Eigen::Vector3d::UnitX();
  }

  double axis_distance(const Eigen::Vector3d& target) const {
    return std::hypot(target.x(), target.y()) + parameters_.object_radius_m;
  }

  // While classifying or locating the left lens goes to the classifier's focal length.
  bool classifier_zoom() const { return phase_ == Phase::classify || phase_ == Phase::locate; }

  bool tracking_matters() const {
    return phase_ != Phase::grip && phase_ != Phase::lift && phase_ != Phase::back_off && phase_ != Phase::place &&
           phase_ != Phase::done;
  }

  bool command(hw::DeviceStatus status, const char* device) {
    if (status == hw::DeviceStatus::ok) return true;
    fail(std::string(device) + ": " + hw::to_string(status));
    return false;
  }

  void enter(Phase next, core::Stamp stamp) {
    if (phase_started_) report_.phases.push_back({phase_, phase_start_, stamp});
    phase_ = next;
    report_.last_phase = next;
    phase_start_ = stamp;
    phase_started_ = true;
  }

  void stop_and_enter(Phase next, core::Stamp stamp) {
    devices_.base.stop();
    enter(next, stamp);
  }

  bool fail(const std::string& why) {
    devices_.base.stop();
    if (phase_ != Phase::failed) {
      report_.failure = why;
      report_.last_phase = phase_;
      report_.phases.push_back({phase_, phase_start_, phase_start_});
      phase_ = Phase::failed;
    }
    return false;
  }

  TaskDevices devices_;
  const classify::PoseClassifier& classifier_;
  std::optional<grip::GripPolicy<double>> policy_;
  TargetSelector selector_;
  Judge judge_;
  std::mt19937_64 rng_{1};
  GrippingTaskParameters parameters_;
  StereoTargetTracker tracker_;
  GazeController gaze_;
  zoom::ZoomPlanner<double> planner_;
  TargetObservation observation_;
  TaskReport report_;
  Phase phase_ = Phase::select_target;
  core::Stamp phase_start_;
  bool phase_started_ = false;
  hw::Pose2 last_odometry_;
  int circle_frames_ = 0;
  double circle_angle_ = 0.0, circle_yaw0_ = 0.0, circle_bearing0_ = 0.0, circle_radius_ = 1.0;
  double training_action_ = 0.0;
  bool measured_ = false;
  double measured_sum_m_ = 0.0;
  bool place_opened_ = false;
};

}  // namespace activesense::task
