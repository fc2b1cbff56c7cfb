#pragma once
/// \file
/// Whether the head follows its commands (an addition of ours, docs/paper_map.md; the paper's
/// robot trusts its encoders). A joint whose encoder froze, or whose motor stalled against an
/// obstacle or a brake, still reads plausibly; the rig delivers its frames, the tracking may
/// even hold a while, and the task would go on with wrong camera poses. A joint is stuck when
/// its commanded goal stays more than `tolerance_rad` from its reading while the reading stays
/// within `still_rad` of where it was, for `stall_s`: a moving joint leaves the band (the
/// slowest vergence speed covers it many times over in stall_s), a joint at its goal is within
/// the tolerance, and encoder noise (0.02 deg in the simulator) stays inside the band.

#include <array>
#include <cmath>
#include <optional>

#include "activesense/core/check.hpp"
#include "activesense/core/angles.hpp"
#include "activesense/core/time.hpp"
#include "activesense/geometry/stereo_head.hpp"

namespace activesense::task {

/// The thresholds of HeadFollowMonitor. stall_s = 0 switches the monitor off
/// (`--without head_follow`).
struct HeadFollowParameters {
  double stall_s = 1.0;                          ///< how long a joint may stand off its goal
  double tolerance_rad = core::deg_to_rad(1.0);  ///< off its goal: further than this
  double still_rad = core::deg_to_rad(0.2);      ///< standing: within this of where it was

  bool enabled() const { return stall_s > 0.0; }
  void validate() const {
    core::require(std::isfinite(stall_s) && stall_s >= 0.0, "head_follow.stall_s", stall_s, "must be >= 0");
    core::require(std::isfinite(tolerance_rad) && tolerance_rad > 0.0, "head_follow.tolerance_rad", tolerance_rad,
                  "must be > 0");
    core::require(std::isfinite(still_rad) && still_rad > 0.0, "head_follow.still_rad", still_rad, "must be > 0");
  }
};

/// The head's three joints, in HeadJointState's order.
enum class HeadJoint { tilt, vergence_left, vergence_right };

inline const char* to_string(HeadJoint joint) {
  switch (joint) {
    case HeadJoint::tilt: return "tilt";
    case HeadJoint::vergence_left: return "left vergence";
    case HeadJoint::vergence_right: return "right vergence";
  }
  return "unknown";
}

/// Watches each joint's reading against the last goal commanded before it. Not thread-safe.
class HeadFollowMonitor {
 public:
  explicit HeadFollowMonitor(HeadFollowParameters parameters = {}) : parameters_(parameters) {
    parameters_.validate();
  }

  /// The goal just sent to the head; readings from the next frame on are held against it.
  void commanded(const geometry::HeadJointState<double>& goal) { goal_ = goal; }

  /// A frame's joint readings: the first joint that has stood off its goal for stall_s, if any.
  std::optional<HeadJoint> update(const geometry::HeadJointState<double>& reading, core::Stamp stamp) {
    if (!parameters_.enabled() || !goal_) return std::nullopt;
    const std::array<double, 3> read{reading.tilt_rad, reading.vergence_left_rad, reading.vergence_right_rad};
    const std::array<double, 3> goal{goal_->tilt_rad, goal_->vergence_left_rad, goal_->vergence_right_rad};
    std::optional<HeadJoint> stuck;
    for (std::size_t j = 0; j < 3; ++j) {
      Standing& s = standing_[j];
      const bool at_goal = std::abs(goal[j] - read[j]) <= parameters_.tolerance_rad;
      if (at_goal || !s.since || std::abs(read[j] - s.reading) > parameters_.still_rad) {
        s = {read[j], stamp};
        continue;
      }
      if (!stuck && core::seconds_between(*s.since, stamp) > parameters_.stall_s) stuck = HeadJoint(j);
    }
    return stuck;
  }

 private:
  struct Standing {
    double reading = 0.0;              ///< where the joint stood when it last moved or was at its goal
    std::optional<core::Stamp> since;  ///< when that was
  };
  HeadFollowParameters parameters_;
  std::optional<geometry::HeadJointState<double>> goal_;
  std::array<Standing, 3> standing_{};
};

}  // namespace activesense::task
