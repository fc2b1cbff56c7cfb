#pragma once
/// \file
/// The phases of the gripping task (section 2.3, Fig. 6), with the measure and locate phases
/// of ours and the training session's explore and rate (section 3.1); docs/task.md lists each
/// phase's entry and exit conditions.

namespace activesense::task {

/// Where a run is. select_target .. place are the gripping run of Fig. 6; explore and rate
/// replace plan_grip and locate .. place in the grip-training session.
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

/// Before classification a loss is "early", after it "late" (the paper's counts, section 3.2).
inline bool early_phase(Phase phase) {
  return phase == Phase::select_target || phase == Phase::approach || phase == Phase::measure ||
         phase == Phase::classify;
}

/// Whether losing the target ends the run in this phase: not once the gripper closes on it.
inline bool tracking_needed(Phase phase) {
  return phase != Phase::grip && phase != Phase::lift && phase != Phase::back_off && phase != Phase::place &&
         phase != Phase::done && phase != Phase::failed;
}

/// Whether the base drives in this phase on the target's estimate (and must wait while no
/// stereo measurement holds the estimate's depth).
inline bool base_follows_target(Phase phase) {
  return phase == Phase::approach || phase == Phase::circle || phase == Phase::final_approach;
}

}  // namespace activesense::task
