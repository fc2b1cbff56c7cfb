#pragma once
/// \file
/// What the gripping task reports: one record per frame (for progress, pictures and
/// publishing) and the outcome of a run.

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/core/time.hpp"
#include "activesense/grip/monte_carlo.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/task/phase.hpp"
#include "activesense/task/target_status.hpp"
#include "activesense/task/task_failure.hpp"
#include "activesense/zoom/zoom_bound.hpp"

namespace activesense::task {

/// One frame of the run.
struct FrameRecord {
  core::Stamp stamp;
  Phase phase = Phase::select_target;
  TargetStatus target = TargetStatus::not_initialised;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the tracked point, head frame
  double position_sd_m = 0.0;                           ///< sqrt(trace P_position)
  double distance_m = 0.0;                              ///< head to axis, horizontally
  double focal_left_px = 0.0, focal_right_px = 0.0;
  hw::Pose2 odometry;
  std::array<Eigen::Vector2d, 2> image_position{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<bool, 2> tracking{false, false};
  int template_px = 0;
  std::optional<zoom::ZoomBound> zoom_bound;  ///< what decided this frame's zoom (none: not planned)
  bool relocated = false;  ///< this frame moved the tracked point (the pose search's region, the circle's recentring); `position` is from before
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
  std::optional<TaskFailure> failure;  ///< why it failed (none on success, or while running)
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

  /// The failure's sentence, empty when there is none.
  std::string failure_message() const { return failure ? failure->message() : std::string(); }
  /// Whether the target was lost (and in which phase: failure->phase).
  bool target_lost() const { return failure && failure->cause == FailureCause::target_lost; }
};

}  // namespace activesense::task
