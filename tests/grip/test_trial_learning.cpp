// Learning a planner from rated trials: every trial an episode, the kernel width chosen by
// leave-one-out cross-validation among the candidates, the cost weight applied.
#include <catch2/catch.hpp>

#include <random>

#include "activesense/grip/trial_learning.hpp"

namespace as = activesense;
using as::core::deg_to_rad;

TEST_CASE("trial learning: the trials are the learner's episodes and the width is the cross-validated one") {
  // Ratings of a smooth function of the resulting pose, with noise: a wide kernel predicts them
  // better than the narrowest candidate.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(0.0, as::core::two_pi<double>);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<as::grip::GripStep<double>> trials;
  for (int i = 0; i < 60; ++i) {
    const double pose = angle(rng), action = angle(rng);
    trials.push_back({1, pose, action, std::clamp(5.0 + 4.0 * std::cos(2.0 * (pose + action)) + noise(rng), 0.0, 10.0)});
  }
  const auto learner = as::grip::learn_from_trials(trials);
  CHECK(learner.episodes().size() == 60);
  CHECK(learner.parameters().cost.weight == Approx(0.1));
  // The same choice as the learner's own cross-validation over the same candidates.
  as::grip::TrialLearningParameters<double> p;
  as::grip::MonteCarloLearner<double> reference(p.learner);
  for (const auto& t : trials) reference.add_episode({t});
  const auto scores = reference.choose_width_by_cross_validation(p.candidate_widths_rad);
  CHECK(learner.parameters().kernel.width_rad == reference.parameters().kernel.width_rad);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : scores) best = std::min(best, s.mean_squared_error);
  for (const auto& s : scores) {
    if (s.width_rad == learner.parameters().kernel.width_rad) CHECK(s.mean_squared_error == best);
  }
  CHECK(learner.parameters().kernel.width_rad > deg_to_rad(5.0));
}

TEST_CASE("trial learning: other candidates and cost weights are used and no trials or no candidates are refused") {
  const std::vector<as::grip::GripStep<double>> trials{{1, 0.0, 1.0, 3.0}, {1, 1.0, 2.0, 7.0}};
  as::grip::TrialLearningParameters<double> p;
  p.learner.cost.weight = 0.4;
  p.candidate_widths_rad = {deg_to_rad(12.0)};
  const auto learner = as::grip::learn_from_trials(trials, p);
  CHECK(learner.parameters().kernel.width_rad == Approx(deg_to_rad(12.0)));
  CHECK(learner.parameters().cost.weight == Approx(0.4));
  CHECK_THROWS_AS(as::grip::learn_from_trials<double>({}, p), as::core::InvalidArgument);
  p.candidate_widths_rad.clear();
  CHECK_THROWS_AS(as::grip::learn_from_trials(trials, p), as::core::InvalidArgument);
}
