#pragma once
/// \file
/// The per-frame active-vision step of the paper (section 2.1-2.3): the target's two trackers
/// and EKF (StereoTargetTracker) with the base's motion taken out, the gaze that keeps it
/// fixated, and the zoom levels: in every phase one optimisation, eq. (5) on the belief
/// predicted to the next frame with the classifier weight w_c of eq. (16) while classifying
/// (the paper: "the same optimization system is then always used for the zoom levels"), or a
/// fixed focal length. The next frame's time and each lens's reach before it (its speed times
/// the period) come from the frame period measured on the stamps (FramePeriod). It computes
/// commands and never calls a device: the task sends them.
///
/// Beyond the paper (docs/paper_map.md): the templates are sized so that they cover
/// `template_footprint_m` of the target, and with `texture_limit` the planner considers no focal
/// length at which a template of `tracking.template_px` would span less than that (too little
/// texture to track); the left lens is free of that limit while classifying.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/task/ego_motion.hpp"
#include "activesense/task/frame_period.hpp"
#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/stereo_target_tracker.hpp"
#include "activesense/vision/stereo_match.hpp"
#include "activesense/zoom/planner.hpp"

namespace activesense::task {

/// Parameters of the active-vision step. Plain value type with documented defaults.
struct ActiveVisionParameters {
  /// The task's defaults: 48-pixel templates, the planner with a 0.99 visibility floor (ours:
  /// `min_visibility` 0 is the paper's) and the templates' half size; the planner's reach per
  /// frame comes from the lenses' speeds and the measured frame period.
  ActiveVisionParameters() {
    tracking.template_px = 48;
    planner.min_visibility = 0.99;
    planner.template_half_size_px = 16.0;
    planner.grid_size = 16;
  }

  StereoTrackerParameters tracking;
  zoom::ZoomPlannerParameters<double> planner;
  bool zoom_planning = true;         ///< eq. (5)/(16) every frame; otherwise fixed_focal_px
  double fixed_focal_px = 1000.0;    ///< both lenses without zoom planning (the right one also while classifying)
  /// Without zoom planning: both lenses (the left one but while classifying) at the focal length
  /// at which a full template covers template_footprint_m at the target's distance, the
  /// fixed-footprint rule, instead of fixed_focal_px (the study's baseline, issue #21).
  bool footprint_zoom = false;
  bool fit_templates = true;         ///< the templates sized to cover template_footprint_m (ours); otherwise tracking.template_px
  bool texture_limit = true;         ///< no focal length at which a full template covers less than template_footprint_m (ours)
  double template_footprint_m = 0.04;  ///< a template covers at most this much of the target (ours)
  int min_template_px = 16;          ///< ... and is never smaller than this
  double selection_min_zncc = 0.6;   ///< the selected left region's match in the right image must reach this
  double lens_deadband = 0.5;        ///< a lens goal closer than this (motor units) to its position is not sent
  int frame_period_window = 9;       ///< the frame period is the median of the last this many intervals

  void validate() const {
    tracking.validate();
    planner.validate();
    core::require_positive("fixed_focal_px", fixed_focal_px);
    core::require_positive("template_footprint_m", template_footprint_m);
    core::require(min_template_px >= 8 && min_template_px <= tracking.template_px, "min_template_px", min_template_px,
                  "must be in [8, tracking.template_px]");
    core::require(selection_min_zncc > -1.0 && selection_min_zncc <= 1.0, "selection_min_zncc", selection_min_zncc,
                  "must be in (-1, 1]");
    core::require(lens_deadband >= 0.0, "lens_deadband", lens_deadband, "must not be negative");
    core::require(frame_period_window >= 1, "frame_period_window", frame_period_window, "must be at least 1");
  }
};

/// What the head and lenses should do after a frame; a field left empty sends nothing.
struct GazeZoomCommand {
  std::optional<geometry::HeadJointState<double>> head;  ///< none: the target cannot be fixated
  std::optional<double> left_position, right_position;   ///< none: within lens_deadband of the lens
  std::optional<zoom::ZoomBound> zoom_bound;             ///< what decided the zoom (none: not planned)
};

/// The classifier's request while classifying (eq. (16)): the left lens at `focal_px`, within
/// `focal_tolerance` of it (a fraction).
struct ClassifierZoom {
  double focal_px = 1000.0;
  double focal_tolerance = 0.01;
};

/// The lenses' top speeds, motor units per second (hw::Lens::max_speed; infinity: unlimited).
struct LensSpeeds {
  double left_per_s = std::numeric_limits<double>::infinity();
  double right_per_s = std::numeric_limits<double>::infinity();
};

/// One target's active vision. Holds copies of the head's and lenses' calibrations. Not thread-safe.
class ActiveVision {
 public:
  ActiveVision(const geometry::StereoHead<double>& head, const geometry::ZoomLensModel<double>& left_lens,
               const geometry::ZoomLensModel<double>& right_lens, const Eigen::Vector3d& head_in_base_m,
               ActiveVisionParameters parameters = {}, LensSpeeds lens_speeds = {})
      : parameters_(validated(std::move(parameters))), head_(head), left_lens_(left_lens),
        right_lens_(right_lens), head_in_base_m_(head_in_base_m), lens_speeds_(lens_speeds),
        tracker_(parameters_.tracking), gaze_(head), planner_(head, left_lens, right_lens, parameters_.planner),
        period_(parameters_.frame_period_window) {
    core::require(head_in_base_m.allFinite(), "head_in_base_m", head_in_base_m.x(), "must be finite");
    core::require(lens_speeds.left_per_s > 0.0 && lens_speeds.right_per_s > 0.0, "lens_speeds", lens_speeds.left_per_s,
                  "must be positive (infinity: unlimited)");
  }

  const ActiveVisionParameters& parameters() const { return parameters_; }
  const StereoTargetTracker& tracker() const { return tracker_; }
  StereoTargetTracker& tracker() { return tracker_; }
  /// The target's estimated position (the tracked surface point), head frame.
  Eigen::Vector3d target() const { return tracker_.filter().state().head<3>(); }
  /// The frame period measured so far (none before the second frame).
  std::optional<core::Duration> frame_period() const { return period_.period(); }

  /// Starts on the selected left region: its match in the right image (selection_min_zncc),
  /// both trackers and the filter. False (nothing changed) when there is no match or either
  /// region cannot be tracked.
  bool select(const hw::StereoFrame& frame, const cv::Rect2d& left, const hw::Pose2& odometry) {
    const cv::Rect box = cv::Rect(left) & cv::Rect(0, 0, frame.left.cols, frame.left.rows);
    const auto match = vision::match_patch(frame.left, box, 1.0, frame.right,
                                           cv::Rect(0, 0, frame.right.cols, frame.right.rows),
                                           parameters_.selection_min_zncc);
    if (!match) return false;
    const cv::Rect2d right(match->top_left.x + (left.x - box.x), match->top_left.y + (left.y - box.y), left.width,
                           left.height);
    if (!tracker_.initialise(frame, head_, left, right)) return false;
    period_.add(frame.stamp);
    last_odometry_ = odometry;
    size_templates(frame);
    return true;
  }

  /// Tracks a frame: the head's motion since the last frame's odometry taken out of the
  /// belief, both trackers, the filter's update, and the templates sized. None (nothing
  /// changed) when the odometry is not finite.
  std::optional<TargetObservation> track(const hw::StereoFrame& frame, const hw::Pose2& odometry) {
    if (!odometry.all_finite()) return std::nullopt;
    if (tracker_.initialised() &&
        !tracker_.apply_ego_motion(head_motion(last_odometry_, odometry, head_in_base_m_))) {
      return std::nullopt;
    }
    last_odometry_ = odometry;
    period_.add(frame.stamp);
    TargetObservation observation = tracker_.update(frame, head_);
    size_templates(frame);
    return observation;
  }

  /// The head's and lenses' goals after `frame`; `classifier` while classifying or locating.
  GazeZoomCommand command(const hw::StereoFrame& frame, std::optional<ClassifierZoom> classifier) const {
    GazeZoomCommand out;
    if (!tracker_.initialised()) return out;
    const Eigen::Vector3d target = this->target();
    out.head = gaze_.goal(target);
    double left = frame.left_lens.position, right = frame.right_lens.position;
    const auto period = period_.period();
    if (!parameters_.zoom_planning) {
      const double focal = parameters_.footprint_zoom ? footprint_focal_px(target) : parameters_.fixed_focal_px;
      left = left_lens_.focal_to_position(classifier ? classifier->focal_px : focal);
      right = right_lens_.focal_to_position(focal);
    } else if (period) {  // (before the second frame the next frame's time is not known: the lenses stay)
      // Eq. (5) on the belief predicted to the next frame, over what the lenses reach before it;
      // w_c of eq. (16) while classifying.
      const double period_s = std::chrono::duration<double>(*period).count();
      const auto predicted = tracker_.predicted(frame.stamp + *period);
      zoom::ZoomPlanningInput<double> in;
      in.position = predicted.state().head<3>();
      in.position_covariance = predicted.covariance().topLeftCorner<3, 3>();
      in.joints = frame.joints;
      in.left_position = frame.left_lens.position;
      in.right_position = frame.right_lens.position;
      in.left_reach = lens_speeds_.left_per_s * period_s;
      in.right_reach = lens_speeds_.right_per_s * period_s;
      if (parameters_.texture_limit) {
        const double cap = footprint_focal_px(target);
        in.max_right_focal_px = cap;
        if (!classifier) in.max_left_focal_px = cap;
      }
      if (classifier) {
        const double preferred = left_lens_.focal_to_position(classifier->focal_px);
        in.classifier.pending = true;
        in.classifier.preferred_left_position = preferred;
        // The band the classification waits for, less the lens's deadband (the lens stops within
        // it of its goal): a goal on the band's edge would leave the lens just outside.
        const double band = std::min(
            std::abs(left_lens_.focal_to_position(classifier->focal_px * (1.0 + classifier->focal_tolerance)) - preferred),
            std::abs(preferred - left_lens_.focal_to_position(classifier->focal_px * (1.0 - classifier->focal_tolerance))));
        in.classifier.tolerance = std::max(0.0, band - parameters_.lens_deadband);
      }
      const auto decision = planner_.plan(in);
      if (decision.ok()) {
        left = decision.left_position;
        right = decision.right_position;
        out.zoom_bound = decision.bound;
      }
    }
    if (std::abs(left - frame.left_lens.position) > parameters_.lens_deadband) out.left_position = left;
    if (std::abs(right - frame.right_lens.position) > parameters_.lens_deadband) out.right_position = right;
    return out;
  }

 private:
  static ActiveVisionParameters validated(ActiveVisionParameters parameters) {
    parameters.validate();
    return parameters;
  }

  // The focal length at which a template of tracking.template_px covers template_footprint_m
  // at the target's distance.
  double footprint_focal_px(const Eigen::Vector3d& target) const {
    return parameters_.tracking.template_px * std::max(0.05, target.norm()) / parameters_.template_footprint_m;
  }

  // The templates cover at most template_footprint_m of the target (less texture of the
  // background), at least min_template_px, at most tracking.template_px (with fit_templates).
  void size_templates(const hw::StereoFrame& frame) {
    if (!parameters_.fit_templates) return;
    const double focal = std::min(frame.left_lens.intrinsics.fx, frame.right_lens.intrinsics.fx);
    const double fitting = parameters_.template_footprint_m * focal / std::max(0.05, target().norm());
    if (!std::isfinite(fitting)) return;
    tracker_.set_template_px(int(std::clamp(std::lround(fitting), long(parameters_.min_template_px),
                                            long(parameters_.tracking.template_px))));
  }

  ActiveVisionParameters parameters_;
  geometry::StereoHead<double> head_;
  geometry::ZoomLensModel<double> left_lens_, right_lens_;
  Eigen::Vector3d head_in_base_m_;
  LensSpeeds lens_speeds_;
  StereoTargetTracker tracker_;
  GazeController gaze_;
  zoom::ZoomPlanner<double> planner_;
  FramePeriod period_;
  hw::Pose2 last_odometry_;
};

}  // namespace activesense::task
