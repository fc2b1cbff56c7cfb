#pragma once
/// \file
/// What the topic devices (head, lens, gripper) share about joint motion: how long a motion
/// takes at a speed, and whether joints are still moving by their readings.

#include <cmath>
#include <vector>

#include "activesense/ros/joint_topics.hpp"

namespace activesense::ros {

/// The time to move from `from` to `to` at `speed` (0: unknown, the controller's default: 0 s).
inline double motion_duration_s(double from, double to, double speed) {
  return speed > 0.0 ? std::abs(to - from) / speed : 0.0;
}

/// Whether any joint moves: its velocity, where published, exceeds `moving`; where not, it is
/// farther than `tolerance` from its goal (`goals` in the same order, or empty: no goal known).
inline bool joints_moving(const std::vector<JointSample>& samples, const std::vector<double>& goals, double moving,
                          double tolerance) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (std::isfinite(samples[i].velocity)) {
      if (std::abs(samples[i].velocity) > moving) return true;
    } else if (i < goals.size() && std::abs(samples[i].position - goals[i]) > tolerance) {
      return true;
    }
  }
  return false;
}

}  // namespace activesense::ros
