#pragma once
/// \file
/// The per-frame active-vision step of the paper (section 2.1-2.3): the target's two trackers
/// and EKF (StereoTargetTracker) with the base's motion taken out, the gaze that keeps it
/// fixated, and the zoom levels: eq. (5) on the belief predicted to the next frame, with the
/// classifier weight w_c of eq. (16) while classifying, or a fixed focal length. It computes
/// commands and never calls a device: the task sends them.
///
/// Beyond the paper (docs/paper_map.md): the templates are sized so that they cover
/// `template_footprint_m` of the target, and with zoom planning the focal lengths are capped so
/// that a template of `tracking.template_px` spans no less than that (too little texture to
/// track otherwise); while classifying, the left lens is driven to the classifier's focal
/// length directly when the planner's reachable candidates fall short of it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/task/ego_motion.hpp"
#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/stereo_target_tracker.hpp"
#include "activesense/vision/stereo_match.hpp"
#include "activesense/zoom/planner.hpp"

namespace activesense::task {

/// Parameters of the active-vision step. Plain value type with documented defaults.
struct ActiveVisionParameters {
  /// The task's defaults: 48-pixel templates, the planner with the sim's lens speed per 25 Hz
  /// frame (400 motor units/s x 40 ms), a 0.99 visibility floor and the templates' half size.
  ActiveVisionParameters() {
    tracking.template_px = 48;
    planner.max_position_step = 400.0 * 0.04;
    planner.min_visibility = 0.99;
    planner.template_half_size_px = 16.0;
    planner.grid_size = 16;
  }

  StereoTrackerParameters tracking;
  zoom::ZoomPlannerParameters<double> planner;
  bool zoom_planning = true;         ///< eq. (5) every frame; otherwise fixed_focal_px
  double fixed_focal_px = 1000.0;    ///< both lenses without zoom planning (the right one also while classifying)
  double template_footprint_m = 0.07;  ///< a template covers at most this much of the target (ours)
  int min_template_px = 16;          ///< ... and is never smaller than this
  double selection_min_zncc = 0.6;   ///< the selected left region's match in the right image must reach this
  double lens_deadband = 0.5;        ///< a lens goal closer than this (motor units) to its position is not sent
  std::chrono::nanoseconds planning_horizon = std::chrono::milliseconds(40);  ///< the belief the planner sees is predicted this far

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
    core::require(planning_horizon.count() >= 0, "planning_horizon", double(planning_horizon.count()),
                  "must not be negative");
  }
};

/// What the head and lenses should do after a frame; a field left empty sends nothing.
struct GazeZoomCommand {
  std::optional<geometry::HeadJointState<double>> head;  ///< none: the target cannot be fixated
  std::optional<double> left_position, right_position;   ///< none: within lens_deadband of the lens
};

/// The lenses' goal while classifying: the left lens at the classifier's focal length.
struct ClassifierZoom {
  double focal_px = 1000.0;
};

/// One target's active vision. Holds copies of the head's and lenses' calibrations. Not thread-safe.
class ActiveVision {
 public:
  ActiveVision(const geometry::StereoHead<double>& head, const geometry::ZoomLensModel<double>& left_lens,
               const geometry::ZoomLensModel<double>& right_lens, const Eigen::Vector3d& head_in_base_m,
               ActiveVisionParameters parameters = {})
      : parameters_(validated(std::move(parameters))), head_(head), left_lens_(left_lens),
        right_lens_(right_lens), head_in_base_m_(head_in_base_m), tracker_(parameters_.tracking), gaze_(head),
        planner_(head, left_lens, right_lens, parameters_.planner) {
    core::require(head_in_base_m.allFinite(), "head_in_base_m", head_in_base_m.x(), "must be finite");
  }

  const ActiveVisionParameters& parameters() const { return parameters_; }
  const StereoTargetTracker& tracker() const { return tracker_; }
  StereoTargetTracker& tracker() { return tracker_; }
  /// The target's estimated position (the tracked surface point), head frame.
  Eigen::Vector3d target() const { return tracker_.filter().state().head<3>(); }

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
    double left = 0.0, right = 0.0;
    if (parameters_.zoom_planning) {
      // Eq. (5) on the belief predicted to the next frame; w_c of eq. (16) while classifying.
      const auto predicted = tracker_.predicted(frame.stamp + parameters_.planning_horizon);
      zoom::ZoomPlanningInput<double> in;
      in.position = predicted.state().head<3>();
      in.position_covariance = predicted.covariance().topLeftCorner<3, 3>();
      in.joints = frame.joints;
      in.left_position = frame.left_lens.position;
      in.right_position = frame.right_lens.position;
      if (classifier) {
        in.classifier.pending = true;
        in.classifier.preferred_left_position = left_lens_.focal_to_position(classifier->focal_px);
        in.classifier.tolerance = 1.0;
      }
      const auto decision = planner_.plan(in);
      left = decision.ok() ? decision.left_position : frame.left_lens.position;
      right = decision.ok() ? decision.right_position : frame.right_lens.position;
      // The lens speed limit can keep every reachable candidate outside w_c's tolerance; the left
      // lens is then driven to the classifier's zoom directly, the planner choosing the right one.
      if (classifier) left = in.classifier.preferred_left_position;
      // A template that covers too little of the target holds too little texture to track:
      // the focal length is capped so that template_px spans template_footprint_m.
      const double cap = parameters_.tracking.template_px * std::max(0.05, target.norm()) /
                         parameters_.template_footprint_m;
      if (!classifier) left = std::min(left, left_lens_.focal_to_position(cap));
      right = std::min(right, right_lens_.focal_to_position(cap));
    } else {
      left = left_lens_.focal_to_position(classifier ? classifier->focal_px : parameters_.fixed_focal_px);
      right = right_lens_.focal_to_position(parameters_.fixed_focal_px);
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

  // The templates cover at most template_footprint_m of the target (less texture of the
  // background), at least min_template_px, at most tracking.template_px.
  void size_templates(const hw::StereoFrame& frame) {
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
  StereoTargetTracker tracker_;
  GazeController gaze_;
  zoom::ZoomPlanner<double> planner_;
  hw::Pose2 last_odometry_;
};

}  // namespace activesense::task
