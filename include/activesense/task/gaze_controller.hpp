#pragma once
/// \file
/// Gaze control (section 2.3): keep the target fixated with the shared tilt and the two
/// vergences, from the filter's estimate of its position in the head frame. Goals outside the
/// joint limits are clamped to them (the target then leaves the image centre, not the head).

#include <algorithm>
#include <optional>

#include "activesense/geometry/stereo_head.hpp"

namespace activesense::task {

/// Fixation goals for the head. Immutable; safe to share.
class GazeController {
 public:
  explicit GazeController(const geometry::StereoHead<double>& head) : head_(head) {}

  /// The joint angles that fixate `target` (head frame), clamped to the limits; none when the
  /// target is not finite or not in front of the head.
  std::optional<geometry::HeadJointState<double>> goal(const Eigen::Vector3d& target) const {
    const auto fixation = head_.fixate(target);
    if (fixation.status != geometry::FixationStatus::ok && fixation.status != geometry::FixationStatus::outside_limits) {
      return std::nullopt;
    }
    const auto& l = head_.limits();
    geometry::HeadJointState<double> q = fixation.joints;
    q.tilt_rad = std::clamp(q.tilt_rad, l.tilt_min_rad, l.tilt_max_rad);
    q.vergence_left_rad = std::clamp(q.vergence_left_rad, l.vergence_min_rad, l.vergence_max_rad);
    q.vergence_right_rad = std::clamp(q.vergence_right_rad, l.vergence_min_rad, l.vergence_max_rad);
    return q;
  }

 private:
  geometry::StereoHead<double> head_;
};

}  // namespace activesense::task
