#pragma once
/// \file
/// The gripping task of the paper (section 2.3, Fig. 6) as explicit phase transitions, and the
/// grip-training session of section 3.1 on the same machinery. One call of step() handles one
/// stereo frame: the active-vision step (ActiveVision: trackers, EKF, gaze, zoom), then the
/// current phase's part: a base controller (base_controllers.hpp), the pose search
/// (pose_search.hpp), the grip policy or the training session (training_session.hpp), the
/// gripper's sequence. The task itself decides only when a phase ends.
///
/// Phases, with their entry and exit conditions (docs/task.md):
///   select_target  the selector names the target's region in the left image; the right region
///                  is its best match in the right image; trackers and EKF start -> approach
///   approach       turn toward the target and drive until the head-to-axis distance (the EKF's
///                  depth plus the object's nominal radius) is classification_distance_m, facing
///                  it -> classify; the first time it faces the target, if measure_pause_s > 0
///                  -> measure
///   measure        the base stands for measure_pause_s while the distance estimate is averaged
///                  (the paper's 10 s pause, section 3.2) -> approach
///   classify       the base stands; the zoom planner takes the left lens to classifier_focal_px
///                  (w_c of eq. (16));
///                  once there and still, the left image is searched for the object's pose
///                  -> plan_grip (training: -> explore)
///   plan_grip      the policy's action for the pose relative to the base's heading -> circle
///   circle         move on the circle around the target by the action, facing it -> locate
///                  (training: -> rate; without locate_after_circling: -> final_approach)
///   locate         the base stands; as in classify, the pose search finds the object's centre;
///                  the tracker is re-centred there (the template has slid over the turning
///                  surface while circling) -> final_approach
///   final_approach drive until the target's surface is final_approach.grip_surface_x_m ahead of
///                  the base centre, centred on it -> grip
///   grip           close the gripper; holding -> lift, not holding -> failed
///   explore, rate  (training) a random action, then the judge's rating -> approach, or done after
///                  the session's trials; the rate phase waits for the judge without a timeout
///                  (the robot stands, tracking) and the next phase's time and the filter start
///                  at the frame after the rating
///   lift, back_off, place   lift, back off (a relative move by odometry), lower to the floor,
///                  open -> done
/// Losing the target (no tracker update for tracking.lost_after_frames frames) before grip fails
/// the run. A device fault fails the run; the base is always stopped at the end. A failure is a
/// TaskFailure value in the report.

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <variant>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/grip/policy.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/task/active_vision.hpp"
#include "activesense/task/base_controllers.hpp"
#include "activesense/task/head_follow_monitor.hpp"
#include "activesense/task/phase.hpp"
#include "activesense/task/pose_search.hpp"
#include "activesense/task/target_geometry.hpp"
#include "activesense/task/task_failure.hpp"
#include "activesense/task/task_report.hpp"
#include "activesense/task/training_session.hpp"

namespace activesense::task {

/// The devices the task drives. The rig holds the cameras, lenses and head.
struct TaskDevices {
  hw::StereoRig& rig;
  hw::Base& base;
  hw::Gripper& gripper;
};

/// Parameters of the task. Lengths in metres, angles in radians, times in seconds; each part's
/// gains and limits are in its own parameters.
struct GrippingTaskParameters {
  ActiveVisionParameters vision;               ///< trackers, filter, templates, zoom
  ApproachParameters approach;
  CircleParameters circle;
  FinalApproachParameters final_approach;
  RelativeMoveParameters back_off;          ///< the motion back with the object
  /// +-12 px vertically: the relocations keep the selection's height (keep_selected_height; the
  /// operator clicks the object's centre), so the object's centre is searched mostly sideways.
  PoseSearchParameters pose_search{48, 12, 5};
  Eigen::Vector3d head_in_base_m = Eigen::Vector3d(0.10, 0.0, 0.80);  ///< the head frame's origin on the base
  double object_radius_m = 0.04;            ///< from the tracked surface to the object's axis, nominal
  double classification_distance_m = 1.0;   ///< head to axis, horizontally (the classifier's training distance)
  double classifier_focal_px = 1000.0;      ///< the left focal length the classifier was trained at
  double classifier_focal_tolerance = 0.01; ///< classify once the left lens is still and within this fraction of it
  double locate_tolerance_rad = 0.5;        ///< locate: the pose seen vs the one expected after circling
  bool locate_after_circling = true;        ///< ours: the locate phase; otherwise circle -> final_approach
  bool recentre_while_circling = true;      ///< ours: while circling, the templates are taken again ...
  int recentre_every_frames = 8;            ///< ... every this many frames, at the front of the object
  /// Ours: the pose search's region and the circle's recentring move the tracked point only where
  /// the right image confirms a surface within confirm_range_m of the expected range (a region
  /// beside the object, on the background, would give two trackers on different things).
  bool confirm_relocation = true;
  double confirm_range_m = 0.05;
  /// Ours: the circle's recentring puts the tracked point back at the height it was selected at,
  /// and the pose search looks around that height (the object stands still and the base moves
  /// on the floor; the templates' re-takes let the point drift).
  bool keep_selected_height = true;
  /// Ours: the circle's recentring takes the tracked point as a material point of the surface,
  /// turned with the object by the angle travelled since it was at the front.
  bool turn_with_object = true;
  double back_off_m = 0.5;                  ///< backing off with the object, straight back
  double measure_pause_s = 0.0;             ///< > 0: the measure phase (the paper's distance measurement)
  double phase_timeout_s = 60.0;            ///< a phase that takes longer fails the run
  /// Ours: a joint that stands off its commanded goal fails the run (head_follow_monitor.hpp).
  HeadFollowParameters head_follow;
  std::chrono::nanoseconds device_timeout = std::chrono::milliseconds(200);

  void validate() const {
    vision.validate();
    approach.validate();
    circle.validate();
    final_approach.validate();
    back_off.validate();
    pose_search.validate();
    head_follow.validate();
    core::require(head_in_base_m.allFinite(), "head_in_base_m", head_in_base_m.x(), "must be finite");
    core::require(object_radius_m >= 0.0, "object_radius_m", object_radius_m, "must not be negative");
    core::require_positive("classification_distance_m", classification_distance_m);
    core::require_positive("classifier_focal_px", classifier_focal_px);
    core::require_positive("classifier_focal_tolerance", classifier_focal_tolerance);
    core::require_positive("locate_tolerance_rad", locate_tolerance_rad);
    core::require(recentre_every_frames >= 1, "recentre_every_frames", recentre_every_frames, "must be at least 1");
    core::require_positive("confirm_range_m", confirm_range_m);
    core::require(back_off_m >= 0.0, "back_off_m", back_off_m, "must not be negative");
    core::require(measure_pause_s >= 0.0, "measure_pause_s", measure_pause_s, "must not be negative");
    core::require_positive("phase_timeout_s", phase_timeout_s);
    core::require(device_timeout.count() > 0, "device_timeout", double(device_timeout.count()), "must be positive");
  }
};

/// The operator's choice of target: its region in the left image of the first frame.
using TargetSelector = std::function<std::optional<cv::Rect2d>(const hw::StereoFrame&)>;

/// The gripping task on any devices: a gripping run with a grip policy, or a training session.
/// Holds references to the devices and the classifier: they must outlive the task. Not thread-safe.
class GrippingTask {
 public:
  /// A gripping run (Fig. 6) with the policy that plans the grip direction.
  GrippingTask(TaskDevices devices, const classify::PoseClassifier& classifier, grip::GripPolicy<double> policy,
               TargetSelector selector, GrippingTaskParameters parameters = {})
      : GrippingTask(devices, classifier, Mission(std::move(policy)), std::move(selector), std::move(parameters)) {}

  /// A grip-training session (section 3.1).
  GrippingTask(TaskDevices devices, const classify::PoseClassifier& classifier, TrainingSession training,
               TargetSelector selector, GrippingTaskParameters parameters = {})
      : GrippingTask(devices, classifier, Mission(std::move(training)), std::move(selector), std::move(parameters)) {}

  /// Called after every frame.
  std::function<void(const FrameRecord&, const hw::StereoFrame&)> on_frame;

  Phase phase() const { return phase_; }
  const TaskReport& report() const { return report_; }
  const GrippingTaskParameters& parameters() const { return parameters_; }
  /// The target's trackers and EKF (its state and covariance, for publishing the estimate).
  const StereoTargetTracker& tracker() const { return vision_.tracker(); }

  /// Runs until done or failed (or max_frames); the base is stopped at the end.
  const TaskReport& run(int max_frames = 100000) {
    while (!ended() && report_.frames < max_frames) step();
    if (!ended()) fail(FailureCause::frame_limit);
    devices_.base.stop();
    return report_;
  }

  /// One frame. Returns false once the run has ended.
  bool step() {
    if (ended()) return false;
    hw::StereoFrame frame;
    if (!check(devices_.rig.grab(frame, parameters_.device_timeout), DeviceCall::camera)) return false;
    ++report_.frames;
    hw::Odometry odometry;
    if (!check(devices_.base.read_odometry(odometry, hw::ReadingTime::at(frame.stamp), parameters_.device_timeout),
               DeviceCall::base_odometry)) {
      return false;
    }
    if (!phase_started_) {
      phase_start_ = frame.stamp;
      phase_started_ = true;
    }
    if (const auto joint = head_follow_.update(frame.joints, frame.stamp)) {
      TaskFailure failure;
      failure.cause = FailureCause::head_not_following;
      failure.joint = *joint;
      return fail(failure);
    }
    if (resume_after_rating_) {
      // The judge may have held this thread while the world's time went on: the robot and the
      // object stood, so the phase's time and the belief start again at this frame.
      resume_after_rating_ = false;
      phase_start_ = frame.stamp;
      vision_.tracker().hold_until(frame.stamp);
    }
    // A judge may take as long as a person takes: the rate phase has no timeout.
    if (phase_ != Phase::rate && core::seconds_between(phase_start_, frame.stamp) > parameters_.phase_timeout_s) {
      return fail(FailureCause::phase_timeout);
    }
    if (phase_ == Phase::select_target) {
      const auto left = selector_ ? selector_(frame) : std::nullopt;
      if (!left || !vision_.select(frame, *left, odometry.pose)) return fail(FailureCause::no_target);
      selected_height_m_ = vision_.target().z();
      enter(Phase::approach, frame.stamp);
    } else {
      const auto observation = vision_.track(frame, odometry.pose);
      if (!observation) return check(hw::DeviceStatus::invalid_reading, DeviceCall::base_odometry);
      observation_ = *observation;
      if (observation_.status == TargetStatus::lost && tracking_needed(phase_)) return fail(FailureCause::target_lost);
    }
    const GazeZoomCommand command = vision_.command(frame, classifier_zoom());
    zoom_bound_ = command.zoom_bound;
    if (!send(command)) return false;
    const Eigen::Vector3d target = vision_.target();
    relocated_ = false;
    act(frame, odometry, target);
    if (on_frame) on_frame(record(frame, odometry, target), frame);
    return !ended();
  }

 private:
  using Mission = std::variant<grip::GripPolicy<double>, TrainingSession>;

  GrippingTask(TaskDevices devices, const classify::PoseClassifier& classifier, Mission mission,
               TargetSelector selector, GrippingTaskParameters parameters)
      : devices_(devices), classifier_(classifier), mission_(std::move(mission)), selector_(std::move(selector)),
        parameters_(validated(std::move(parameters))), head_follow_(parameters_.head_follow),
        vision_(devices.rig.head().geometry(), devices.rig.left_lens().calibration(),
                devices.rig.right_lens().calibration(), parameters_.head_in_base_m, parameters_.vision,
                LensSpeeds{devices.rig.left_lens().max_speed(), devices.rig.right_lens().max_speed()}) {}

  static GrippingTaskParameters validated(GrippingTaskParameters parameters) {
    parameters.validate();
    return parameters;
  }

  bool ended() const { return phase_ == Phase::done || phase_ == Phase::failed; }
  bool training() const { return std::holds_alternative<TrainingSession>(mission_); }
  bool classifier_phase() const { return phase_ == Phase::classify || phase_ == Phase::locate; }
  std::optional<ClassifierZoom> classifier_zoom() const {
    return classifier_phase() ? std::optional<ClassifierZoom>(ClassifierZoom{parameters_.classifier_focal_px,
                                                                             parameters_.classifier_focal_tolerance})
                              : std::nullopt;
  }

  // ------------------------------------------------------------ phases

  void act(const hw::StereoFrame& frame, const hw::Odometry& odometry, const Eigen::Vector3d& target) {
    const Eigen::Vector3d in_base = target + parameters_.head_in_base_m;
    const double bearing = std::atan2(in_base.y(), in_base.x());
    // Driving on a belief that no stereo measurement holds in depth would drift: the base waits
    // (one camera constrains only the direction) until both cameras see the target again.
    if (base_follows_target(phase_) && observation_.status != TargetStatus::stereo) {
      drive({});
      return;
    }
    switch (phase_) {
      case Phase::approach: {
        const auto a = approach_command(parameters_.approach, bearing,
                                        axis_distance(target, parameters_.object_radius_m) -
                                            parameters_.classification_distance_m);
        if (a.facing && !measured_ && parameters_.measure_pause_s > 0.0) {
          measured_ = true;
          stop_and_enter(Phase::measure, frame.stamp);
        } else if (a.command.done) {
          stop_and_enter(Phase::classify, frame.stamp);
        } else {
          drive(a.command.velocity);
        }
        break;
      }
      case Phase::measure:
        drive({});
        measured_sum_m_ += axis_distance(target, parameters_.object_radius_m);
        report_.measured_frames += 1;
        if (core::seconds_between(phase_start_, frame.stamp) >= parameters_.measure_pause_s) {
          report_.measured_distance_m = measured_sum_m_ / report_.measured_frames;
          enter(Phase::approach, frame.stamp);
        }
        break;
      case Phase::classify:
      case Phase::locate: search_pose_when_ready(frame, target); break;
      case Phase::plan_grip: {
        const auto decision =
            std::get<grip::GripPolicy<double>>(mission_).decide({report_.object_class, report_.classified_pose_rad});
        if (!decision.ok()) {
          fail(FailureCause::no_grip_action);
          break;
        }
        report_.planned_action_rad = decision.action_rad;
        start_circle(decision.action_rad, odometry.pose.yaw_rad, bearing, in_base, frame.stamp);
        break;
      }
      case Phase::explore: {
        // Section 3.1: a random movement around the object.
        report_.planned_action_rad = std::get<TrainingSession>(mission_).explore();
        start_circle(report_.planned_action_rad, odometry.pose.yaw_rad, bearing, in_base, frame.stamp);
        break;
      }
      case Phase::circle: circle_step(frame, odometry, target, bearing); break;
      case Phase::rate: {
        auto& session = std::get<TrainingSession>(mission_);
        const TrialOutcome outcome = session.rate(report_.object_class, report_.classified_pose_rad);
        if (outcome == TrialOutcome::waiting) break;  // the robot stands, tracking, until the judge answers
        resume_after_rating_ = true;
        report_.training = session.steps();
        if (outcome == TrialOutcome::complete) report_.success = true;
        // The next trial starts from the classification distance again, facing the object.
        enter(outcome == TrialOutcome::next_trial ? Phase::approach : Phase::done, frame.stamp);
        break;
      }
      case Phase::final_approach: {
        const auto f = final_approach_command(parameters_.final_approach, in_base);
        if (f.done) {
          stop_and_enter(Phase::grip, frame.stamp);
          check(devices_.gripper.close(parameters_.device_timeout), DeviceCall::gripper);
        } else {
          drive(f.velocity);
        }
        break;
      }
      case Phase::grip:
      case Phase::lift:
      case Phase::place: gripper_step(frame, odometry); break;
      case Phase::back_off: {
        const BaseCommand b = back_off_->step(odometry.pose);
        if (b.done) {
          stop_and_enter(Phase::place, frame.stamp);
          check(devices_.gripper.lower(parameters_.device_timeout), DeviceCall::gripper);
          place_opened_ = false;
        } else {
          drive(b.velocity);
        }
        break;
      }
      default: break;
    }
  }

  // Classify and locate: once the left lens is still at the classifier's focal length, the pose
  // search; the tracked point goes back to the object's front where it found the object.
  void search_pose_when_ready(const hw::StereoFrame& frame, const Eigen::Vector3d& target) {
    const double f = frame.left_lens.intrinsics.fx, wanted = parameters_.classifier_focal_px;
    if (frame.left_lens.moving || std::abs(f - wanted) > parameters_.classifier_focal_tolerance * wanted) {
      return;  // the zoom (w_c of eq. (16)) brings the left lens there
    }
    const auto& head = devices_.rig.head().geometry();
    const double r = parameters_.object_radius_m;
    // With confirm_relocation only regions whose front the right image confirms are candidates.
    PoseCandidateCheck check;
    if (parameters_.confirm_relocation) {
      check = [&](const Eigen::Vector3d& axis) {
        return vision_.tracker().confirm(frame, head, surface_in_front(axis, r), parameters_.confirm_range_m).has_value();
      };
    }
    const auto found = search_pose(classifier_, frame.left, frame.cameras(head).left,
                                   at_selected_height(axis_behind(target, r)), parameters_.pose_search, check);
    if (!found.in_view) return;
    if (!found.ok()) {
      if (phase_ == Phase::classify) report_.classification = found.classification;
      TaskFailure failure;
      failure.cause = FailureCause::classification;
      failure.classifier_status = found.classification.status;
      fail(failure);
      return;
    }
    // After circling, the object must look as the classified pose and the circle predict
    // (within locate_tolerance_rad); otherwise the best region is not the object, and the
    // tracking is left as it is. So it is when no region was confirmed (the classification is
    // then the best region's all the same).
    const bool trusted = phase_ == Phase::classify ||
                         std::abs(core::wrap_pi(found.pose_rad - (report_.classified_pose_rad - report_.circled_rad))) <=
                             parameters_.locate_tolerance_rad;
    if (trusted && found.accepted && relocate(frame, surface_in_front(found.axis, r))) turned_since_front_rad_ = 0.0;
    if (phase_ == Phase::locate) {
      report_.located_pose_rad = found.pose_rad;
      enter(Phase::final_approach, frame.stamp);
      return;
    }
    report_.object_class = found.classification.best().object_class;
    report_.classified_pose_rad = found.pose_rad;
    report_.classification = found.classification;
    enter(training() ? Phase::explore : Phase::plan_grip, frame.stamp);
  }

  void start_circle(double action_rad, double yaw_rad, double bearing_rad, const Eigen::Vector3d& in_base,
                    core::Stamp stamp) {
    circle_.emplace(parameters_.circle, core::wrap_pi(action_rad), yaw_rad, bearing_rad,
                    std::hypot(in_base.x(), in_base.y()));
    // The point was last at the front before the turn carried over (none after a relocation).
    front_travelled_rad_ = -turned_since_front_rad_;
    enter(Phase::circle, stamp);
  }

  void circle_step(const hw::StereoFrame& frame, const hw::Odometry& odometry, const Eigen::Vector3d& target,
                   double bearing) {
    const Eigen::Vector3d in_base = target + parameters_.head_in_base_m;
    const BaseCommand c = circle_->step(odometry.pose.yaw_rad, bearing, std::hypot(in_base.x(), in_base.y()));
    if (c.done) {
      report_.circled_rad = circle_->travelled_rad(odometry.pose.yaw_rad, bearing);
      turned_since_front_rad_ = report_.circled_rad - front_travelled_rad_;
      stop_and_enter(training()                         ? Phase::rate
                     : parameters_.locate_after_circling ? Phase::locate
                                                         : Phase::final_approach,
                     frame.stamp);
      return;
    }
    // The tracked surface point turns away with the object as the robot circles it: every few
    // frames it is moved back to the object's front, the axis found behind the point turned
    // back by the angle travelled since it was last at the front (turn_with_object; otherwise
    // the axis straight behind the point). Confirmed by the right image (confirm_relocation), or
    // else left as it is until the next time.
    if (parameters_.recentre_while_circling && ++circle_frames_ % parameters_.recentre_every_frames == 0) {
      const double r = parameters_.object_radius_m;
      const double travelled = circle_->travelled_rad(odometry.pose.yaw_rad, bearing);
      const Eigen::Vector3d axis = parameters_.turn_with_object
                                       ? axis_behind_turned(target, r, front_travelled_rad_ - travelled)
                                       : axis_behind(target, r);
      if (relocate(frame, at_selected_height(surface_in_front(axis, r)))) front_travelled_rad_ = travelled;
    }
    drive(c.velocity);
  }

  // Moves the tracked point to `point`: only where the right image confirms it
  // (confirm_relocation), else as recentre() does. False: not moved.
  bool relocate(const hw::StereoFrame& frame, const Eigen::Vector3d& point) {
    auto& tracker = vision_.tracker();
    const auto& head = devices_.rig.head().geometry();
    if (!parameters_.confirm_relocation) return relocated_ = tracker.recentre(frame, head, point);
    const auto confirmed = tracker.confirm(frame, head, point, parameters_.confirm_range_m);
    return relocated_ = confirmed && tracker.recentre(frame, *confirmed);
  }

  // A relocation's point at the selection's height (keep_selected_height).
  Eigen::Vector3d at_selected_height(Eigen::Vector3d point) const {
    if (parameters_.keep_selected_height) point.z() = selected_height_m_;
    return point;
  }

  void gripper_step(const hw::StereoFrame& frame, const hw::Odometry& odometry) {
    hw::GripperState state;
    const auto t = parameters_.device_timeout;
    if (!check(devices_.gripper.read_state(state, hw::ReadingTime::latest(), t), DeviceCall::gripper) || state.busy) {
      return;
    }
    report_.gripper = state;
    switch (phase_) {
      case Phase::grip:
        if (!state.holding) {
          fail(FailureCause::not_holding);
          return;
        }
        check(devices_.gripper.lift(t), DeviceCall::gripper);
        enter(Phase::lift, frame.stamp);
        break;
      case Phase::lift:
        back_off_.emplace(parameters_.back_off, odometry.pose, hw::Pose2{-parameters_.back_off_m, 0.0, 0.0});
        enter(Phase::back_off, frame.stamp);
        break;
      case Phase::place:
        if (!place_opened_) {
          check(devices_.gripper.open(t), DeviceCall::gripper);
          place_opened_ = true;
        } else {
          report_.success = true;
          enter(Phase::done, frame.stamp);
        }
        break;
      default: break;
    }
  }

  // ------------------------------------------------------------ devices, phases, the report

  bool send(const GazeZoomCommand& command) {
    const auto t = parameters_.device_timeout;
    if (command.head) {
      if (!check(devices_.rig.head().command(*command.head, {}, t), DeviceCall::head)) return false;
      head_follow_.commanded(*command.head);
    }
    if (command.left_position &&
        !check(devices_.rig.left_lens().command_position(*command.left_position, t), DeviceCall::left_lens)) {
      return false;
    }
    return !command.right_position ||
           check(devices_.rig.right_lens().command_position(*command.right_position, t), DeviceCall::right_lens);
  }

  void drive(const hw::BaseVelocity& velocity) {
    check(devices_.base.command_velocity(velocity, parameters_.device_timeout), DeviceCall::base);
  }

  bool check(hw::DeviceStatus status, DeviceCall call) {
    if (status == hw::DeviceStatus::ok) return true;
    TaskFailure failure;
    failure.call = call;
    failure.status = status;
    return fail(failure);
  }

  bool fail(FailureCause cause) {
    TaskFailure failure;
    failure.cause = cause;
    return fail(failure);
  }

  bool fail(TaskFailure failure) {
    devices_.base.stop();
    if (phase_ != Phase::failed) {
      failure.phase = phase_;
      report_.failure = failure;
      report_.last_phase = phase_;
      report_.phases.push_back({phase_, phase_start_, phase_start_});
      phase_ = Phase::failed;
    }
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

  FrameRecord record(const hw::StereoFrame& frame, const hw::Odometry& odometry, const Eigen::Vector3d& target) const {
    FrameRecord r;
    r.stamp = frame.stamp;
    r.phase = phase_;
    r.target = observation_.status;
    r.position = target;
    r.position_sd_m = std::sqrt(vision_.tracker().filter().covariance().topLeftCorner<3, 3>().trace());
    r.distance_m = axis_distance(r.position, parameters_.object_radius_m);
    r.focal_left_px = frame.left_lens.intrinsics.fx;
    r.focal_right_px = frame.right_lens.intrinsics.fx;
    r.odometry = odometry.pose;
    for (std::size_t i = 0; i < 2; ++i) {
      r.image_position[i] = observation_.tracks[i].position;
      r.tracking[i] = observation_.tracks[i].status == vision::TrackStatus::tracking;
    }
    r.template_px = vision_.tracker().parameters().template_px;
    r.zoom_bound = zoom_bound_;
    r.relocated = relocated_;
    return r;
  }

  TaskDevices devices_;
  const classify::PoseClassifier& classifier_;
  Mission mission_;
  TargetSelector selector_;
  GrippingTaskParameters parameters_;
  HeadFollowMonitor head_follow_;
  ActiveVision vision_;
  TargetObservation observation_;
  TaskReport report_;
  Phase phase_ = Phase::select_target;
  core::Stamp phase_start_;
  bool phase_started_ = false;
  std::optional<CircleController> circle_;
  std::optional<RelativeMove> back_off_;
  int circle_frames_ = 0;
  double front_travelled_rad_ = 0.0;  // the circle's angle travelled when the point was last at the front
  double turned_since_front_rad_ = 0.0;  // the angle circled since then, carried from one circle to the next
  double selected_height_m_ = 0.0;  // the target's height in the head frame when selected
  bool measured_ = false;
  double measured_sum_m_ = 0.0;
  bool place_opened_ = false;
  bool relocated_ = false;  // this frame moved the tracked point (relocate())
  bool resume_after_rating_ = false;
  std::optional<zoom::ZoomBound> zoom_bound_;
};

}  // namespace activesense::task
