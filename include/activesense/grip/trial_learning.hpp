#pragma once
/// \file
/// A grip planner learnt from the rated trials of a training session (section 3.1): each trial
/// is a one-step episode of the Monte Carlo learner (eq. (9)-(12)), the movement cost of eq. (8)
/// is weighted by `learner.cost.weight`, and the kernel width of eq. (13) is chosen among
/// `candidate_widths_rad` by leave-one-out cross-validation. The one routine for every program
/// that trains a planner (train_grip, grip_demo, grip_experiment, the ROS node).

#include <vector>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/grip/monte_carlo.hpp"

namespace activesense::grip {

/// How trials become a learner. Plain value type with documented defaults.
template <typename Scalar>
struct TrialLearningParameters {
  TrialLearningParameters() { learner.cost.weight = Scalar(0.1); }

  LearnerParameters<Scalar> learner;  ///< cost weight 0.1 (the rating's 0..10 against radians moved)
  std::vector<Scalar> candidate_widths_rad{core::deg_to_rad(Scalar(5)), core::deg_to_rad(Scalar(10)),
                                           core::deg_to_rad(Scalar(15)), core::deg_to_rad(Scalar(20)),
                                           core::deg_to_rad(Scalar(30))};

  void validate() const {
    learner.validate();
    core::require(!candidate_widths_rad.empty(), "candidate_widths_rad", candidate_widths_rad.size(),
                  "must not be empty");
  }
};

/// The learner of `trials` (each a one-step episode). Throws core::InvalidArgument for no
/// trials or bad parameters. With too few trials to cross-validate, the first candidate width
/// is kept.
template <typename Scalar>
MonteCarloLearner<Scalar> learn_from_trials(const std::vector<GripStep<Scalar>>& trials,
                                            const TrialLearningParameters<Scalar>& parameters = {}) {
  parameters.validate();
  core::require(!trials.empty(), "trials", trials.size(), "must not be empty");
  MonteCarloLearner<Scalar> learner(parameters.learner);
  for (const auto& step : trials) learner.add_episode({step});
  learner.choose_width_by_cross_validation(parameters.candidate_widths_rad);
  return learner;
}

}  // namespace activesense::grip
