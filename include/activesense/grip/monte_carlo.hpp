#pragma once
/// \file
/// Monte Carlo learning of the action values, eq. (9)-(10) of the paper. An episode is a
/// sequence of steps (s_t, a_t) each followed by a rating; the reward is the rating minus the
/// movement cost of eq. (8), r_{t+1} = rating_t - cost(a_t), and the return of step t is
/// R_t = sum_n gamma^n r_{t+n+1} (eq. (9)); gamma = 0 reproduces the paper's one-step episodes.
/// Q(s, a) is the mean of the returns collected for a state-action pair (every visit), and the
/// continuous Q^ of eq. (12) regresses those means over the resulting poses.
///
/// Also: the training log (every episode as it was given), and the choice of the kernel width D
/// by leave-one-out cross-validation.

#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

#include "activesense/core/check.hpp"
#include "activesense/grip/action_value.hpp"
#include "activesense/grip/policy.hpp"

namespace activesense::grip {

/// One step of an episode: the state the classifier reported, the action taken, the rating
/// the judge gave (0 worst .. MAX best).
template <typename Scalar>
struct GripStep {
  int object_class = 0;
  Scalar pose_rad = Scalar(0);
  Scalar action_rad = Scalar(0);
  Scalar rating = Scalar(0);
};

/// The mean return of one state-action pair.
template <typename Scalar>
struct StateActionValue {
  int object_class;
  Scalar pose_rad;
  Scalar action_rad;
  Scalar mean_return;
  std::size_t count;
};

/// Learning parameters. Plain value type.
template <typename Scalar>
struct LearnerParameters {
  Scalar discount = Scalar(0);  ///< gamma in [0, 1] of eq. (9)
  MovementCost<Scalar> cost;
  /// decoupled: of two equally good grip directions the closer one wins, as the paper reports;
  /// in_returns (the literal reading of eq. (8) with (12)) plans the same resulting pose from
  /// every pose (docs/grip.md)
  CostHandling cost_handling = CostHandling::decoupled;
  KernelParameters<Scalar> kernel;

  void validate() const {
    core::require_in_range("discount", discount, Scalar(0), Scalar(1));
    cost.validate();
    kernel.validate();
  }
};

/// Leave-one-out score of one kernel width.
template <typename Scalar>
struct BandwidthScore {
  Scalar width_rad;
  Scalar mean_squared_error;  ///< over the samples that keep support without themselves
  std::size_t scored;
};

/// Every-visit Monte Carlo learner. Not safe for concurrent modification; the action-value
/// functions and policies it produces are immutable snapshots.
template <typename Scalar>
class MonteCarloLearner {
 public:
  explicit MonteCarloLearner(LearnerParameters<Scalar> parameters = {}) : parameters_(parameters) {
    parameters_.validate();
  }

  const LearnerParameters<Scalar>& parameters() const { return parameters_; }

  /// Records an episode and its returns. Throws core::InvalidArgument (recording nothing) for
  /// an empty episode, non-finite values, a rating outside [0, MAX] or returns whose sum over a
  /// state-action pair is not finite.
  void add_episode(const std::vector<GripStep<Scalar>>& steps) {
    core::require(!steps.empty(), "episode", steps.size(), "must have at least one step");
    for (const auto& step : steps) {
      core::require_finite("pose_rad", step.pose_rad);
      core::require_finite("action_rad", step.action_rad);
      core::require_in_range("rating", step.rating, Scalar(0), parameters_.cost.max_reward);
    }
    // R_t = r_{t+1} + gamma R_{t+1}, from the end of the episode backwards.
    Scalar future = Scalar(0);
    std::vector<Scalar> returns(steps.size());
    for (std::size_t t = steps.size(); t-- > 0;) {
      future = steps[t].rating - parameters_.cost(steps[t].action_rad) + parameters_.discount * future;
      returns[t] = future;
    }
    // The pairs' sums with this episode, checked finite before anything is recorded (ratings
    // and costs near the largest Scalar overflow when added).
    std::map<Key, Stats> updated;
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const Key key{steps[t].object_class, core::wrap_two_pi(steps[t].pose_rad), core::wrap_two_pi(steps[t].action_rad)};
      auto [it, fresh] = updated.try_emplace(key);
      if (fresh) {
        const auto old = pairs_.find(key);
        if (old != pairs_.end()) it->second = old->second;
      }
      it->second.sum += returns[t];
      ++it->second.count;
      core::require_finite("sum of returns of a state-action pair", it->second.sum);
    }
    for (const auto& [key, stats] : updated) pairs_[key] = stats;
    episodes_.push_back(steps);
  }

  /// The training log: every episode, in the order given.
  const std::vector<std::vector<GripStep<Scalar>>>& episodes() const { return episodes_; }

  /// Q(s, a) of eq. (10): the mean return of every visited pair.
  std::vector<StateActionValue<Scalar>> state_action_values() const {
    std::vector<StateActionValue<Scalar>> values;
    for (const auto& [key, stats] : pairs_) {
      values.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), stats.sum / Scalar(stats.count), stats.count});
    }
    return values;
  }

  /// Q^ of eq. (12) over the pairs collected so far, with the learner's kernel and cost handling.
  ActionValueFunction<Scalar> action_value() const { return action_value(parameters_.kernel); }

  /// Q^ with another kernel.
  ActionValueFunction<Scalar> action_value(const KernelParameters<Scalar>& kernel) const {
    return ActionValueFunction<Scalar>(KernelRegression<Scalar>(regression_samples(), kernel), parameters_.cost,
                                       parameters_.cost_handling);
  }

  /// The greedy policy of eq. (15) over the current Q^.
  GripPolicy<Scalar> policy(const PolicyParameters<Scalar>& parameters = {}) const {
    return GripPolicy<Scalar>(action_value(), parameters);
  }

  /// Leave-one-out cross-validation of the kernel width: for each candidate D, the mean squared
  /// error of predicting each pair's value from all the others (pairs left without support are
  /// not scored). Sets the learner's width to the best candidate and returns every score.
  /// Throws core::InvalidArgument for an empty candidate list or an invalid width. Computed in
  /// double whatever Scalar is: a pair's own weight is removed by subtraction, W - 1, which in
  /// float keeps few digits where the others weigh little (scores 6 % off on 50 pairs at 0.5
  /// degrees).
  std::vector<BandwidthScore<Scalar>> choose_width_by_cross_validation(const std::vector<Scalar>& candidates_rad) {
    core::require(!candidates_rad.empty(), "candidates_rad", candidates_rad.size(), "must not be empty");
    std::vector<ThetaSample<double>> samples;
    for (const auto& s : regression_samples()) samples.push_back({s.object_class, double(s.theta_rad), double(s.value)});
    std::vector<BandwidthScore<Scalar>> scores;
    for (Scalar width : candidates_rad) {
      KernelParameters<Scalar> kernel = parameters_.kernel;
      kernel.width_rad = width;
      kernel.validate();
      const KernelRegression<double> regression(samples, {double(width), double(kernel.weight_floor)});
      double squared = 0.0;
      std::size_t scored = 0;
      for (const auto& sample : samples) {
        const auto e = regression.evaluate(sample.object_class, sample.theta_rad);
        // Remove the sample's own contribution (kernel weight exp(0) = 1).
        const double others = e.weight_sum - 1.0;
        if (!e.ok() || !(others > 1e-6)) continue;
        const double prediction = (e.value * e.weight_sum - sample.value) / others;
        squared += (prediction - sample.value) * (prediction - sample.value);
        ++scored;
      }
      scores.push_back({width, scored ? Scalar(squared / double(scored)) : std::numeric_limits<Scalar>::infinity(),
                        scored});
    }
    const BandwidthScore<Scalar>* best = &scores.front();
    for (const auto& score : scores) {
      if (score.mean_squared_error < best->mean_squared_error) best = &score;
    }
    parameters_.kernel.width_rad = best->width_rad;
    return scores;
  }

 private:
  using Key = std::tuple<int, Scalar, Scalar>;  // class, pose, action (wrapped)
  struct Stats {
    Scalar sum = Scalar(0);
    std::size_t count = 0;
  };

  // The values the regression sees: mean returns at the resulting poses; with decoupled costs,
  // the producing action's own cost added back.
  std::vector<ThetaSample<Scalar>> regression_samples() const {
    std::vector<ThetaSample<Scalar>> samples;
    samples.reserve(pairs_.size());
    for (const auto& [key, stats] : pairs_) {
      const auto [object_class, pose, action] = key;
      Scalar value = stats.sum / Scalar(stats.count);
      if (parameters_.cost_handling == CostHandling::decoupled) value += parameters_.cost(action);
      samples.push_back({object_class, resulting_pose(GripState<Scalar>{object_class, pose}, action), value});
    }
    return samples;
  }

  LearnerParameters<Scalar> parameters_;
  std::map<Key, Stats> pairs_;
  std::vector<std::vector<GripStep<Scalar>>> episodes_;
};

}  // namespace activesense::grip
