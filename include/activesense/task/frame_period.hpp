#pragma once
/// \file
/// The camera's frame period as the task measures it from the frames' stamps: the time to the
/// next frame, for the zoom planner's prediction (eq. (5) is evaluated on the belief at the next
/// observation) and for how far a lens gets before it (its speed times the period). Measured,
/// because the robot's rate is not a constant of the library: 25 Hz in the simulator, 5.5-6
/// estimates per second on the paper's robot.

#include <algorithm>
#include <deque>
#include <optional>
#include <vector>

#include "activesense/core/check.hpp"
#include "activesense/core/time.hpp"

namespace activesense::task {

/// The median of the last `window` intervals between increasing frame stamps. Not thread-safe.
class FramePeriod {
 public:
  explicit FramePeriod(int window = 9) : window_(window) {
    core::require(window >= 1, "window", window, "must be at least 1");
  }

  /// A frame's stamp; one not after the last is ignored (a repeated or reordered frame).
  void add(core::Stamp stamp) {
    if (last_ && !(*last_ < stamp)) return;
    if (last_) {
      intervals_.push_back(stamp - *last_);
      if (int(intervals_.size()) > window_) intervals_.pop_front();
    }
    last_ = stamp;
  }

  /// None until two frames have been seen.
  std::optional<core::Duration> period() const {
    if (intervals_.empty()) return std::nullopt;
    std::vector<core::Duration> sorted(intervals_.begin(), intervals_.end());
    const auto middle = sorted.begin() + std::ptrdiff_t(sorted.size() / 2);
    std::nth_element(sorted.begin(), middle, sorted.end());
    return *middle;
  }

 private:
  int window_;
  std::optional<core::Stamp> last_;
  std::deque<core::Duration> intervals_;
};

}  // namespace activesense::task
