#pragma once
/// \file
/// The grip-training session of section 3.1: in front of the object the robot classifies its
/// pose, moves around it by a random amount (the exploration), and a judge rates how well the
/// object could be gripped from there (0..10); the trials are the Monte Carlo learner's
/// one-step episodes (grip::learn_from_trials). The gripping task runs the session's phases
/// (explore, rate) in place of planning and gripping. A judge may take as long as a person
/// takes: it is asked on every frame of the rate phase until it answers (JudgeAnswer::pending
/// meanwhile), so the robot stands and keeps the target tracked while it waits.

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/grip/exploration.hpp"
#include "activesense/grip/monte_carlo.hpp"

namespace activesense::task {

/// A judge's answer when asked for a trial's rating.
struct JudgeAnswer {
  enum class Kind {
    rated,    ///< `rating` (0..10) is the trial's
    pending,  ///< not yet: ask again on the next frame
    stopped,  ///< end the session
  };
  Kind kind = Kind::pending;
  int rating = 0;

  static JudgeAnswer rated(int value) { return {Kind::rated, value}; }
  static JudgeAnswer pending() { return {Kind::pending, 0}; }
  static JudgeAnswer stopped() { return {Kind::stopped, 0}; }
};

/// The judge of trial `trial` (1, 2, ...): asked once per frame of the rate phase until it
/// answers; the first call for a trial is the request for its rating.
using Judge = std::function<JudgeAnswer(int trial)>;

/// What the session does after asking the judge.
enum class TrialOutcome {
  waiting,     ///< the judge has not answered yet
  next_trial,  ///< rated; more trials to go
  complete,    ///< rated; that was the last trial
  stopped,     ///< the judge stopped the session (no rating)
};

/// A session of `trials` trials rated by `judge`, exploring with a generator seeded by `seed`.
/// Not thread-safe; the judge is called from rate() only.
class TrainingSession {
 public:
  TrainingSession(int trials, Judge judge, std::uint64_t seed)
      : trials_(trials), judge_(std::move(judge)), rng_(seed) {
    core::require(trials >= 1, "trials", trials, "must be at least 1");
    core::require(bool(judge_), "judge", 0, "must be callable");
  }

  int trials() const { return trials_; }
  /// The trials rated so far.
  const std::vector<grip::GripStep<double>>& steps() const { return steps_; }

  /// The next trial's movement around the object: uniform on the circle, in [0, 2 pi).
  double explore() {
    action_rad_ = core::wrap_two_pi(grip::uniform_action<double>(rng_));
    return action_rad_;
  }

  /// Asks the judge to rate the trial just explored from the classified class and pose.
  /// Throws core::InvalidArgument for a rating outside 0..10.
  TrialOutcome rate(int object_class, double pose_rad) {
    const JudgeAnswer answer = judge_(int(steps_.size()) + 1);
    if (answer.kind == JudgeAnswer::Kind::pending) return TrialOutcome::waiting;
    if (answer.kind == JudgeAnswer::Kind::stopped) return TrialOutcome::stopped;
    core::require(answer.rating >= 0 && answer.rating <= 10, "rating", answer.rating, "must be in 0..10");
    steps_.push_back({object_class, pose_rad, action_rad_, double(answer.rating)});
    return int(steps_.size()) >= trials_ ? TrialOutcome::complete : TrialOutcome::next_trial;
  }

 private:
  int trials_;
  Judge judge_;
  std::mt19937_64 rng_;
  double action_rad_ = 0.0;
  std::vector<grip::GripStep<double>> steps_;
};

}  // namespace activesense::task
