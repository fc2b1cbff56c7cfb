#pragma once
/// \file
/// The state of the stereo target tracking after a frame (StereoTargetTracker), alone, for the
/// task's report and whatever publishes it without the tracker.

namespace activesense::task {

/// The tracking state after a frame.
enum class TargetStatus {
  not_initialised,
  stereo,  ///< both cameras updated the filter
  mono,    ///< one camera did
  coasting,  ///< no camera did this frame; the filter predicted
  lost,      ///< no update for lost_after_frames frames
};

inline const char* to_string(TargetStatus status) {
  switch (status) {
    case TargetStatus::not_initialised: return "not_initialised";
    case TargetStatus::stereo: return "stereo";
    case TargetStatus::mono: return "mono";
    case TargetStatus::coasting: return "coasting";
    case TargetStatus::lost: return "lost";
  }
  return "unknown";
}

}  // namespace activesense::task
