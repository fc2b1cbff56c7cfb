#include "activesense/grip/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "support/grip_world.hpp"

using activesense::core::deg_to_rad;
using activesense::grip::CostHandling;
using activesense::grip::GripStep;
using activesense::grip::LearnerParameters;
using activesense::grip::MonteCarloLearner;

TEST_CASE("monte carlo: returns follow eq. (9) with discount and movement cost", "[grip][monte_carlo]") {
  LearnerParameters<double> p;
  p.discount = 0.5;
  p.cost = {0.2, 10.0};
  MonteCarloLearner<double> learner(p);
  // Ratings 6, 8, 10; the second action (90 degrees) costs 0.2 * 10 * 90/360 = 0.5.
  learner.add_episode({{0, 0.1, 0.0, 6.0}, {0, 0.1, deg_to_rad(90.0), 8.0}, {0, 0.2, 0.0, 10.0}});
  const auto values = learner.state_action_values();
  REQUIRE(values.size() == 3);
  // Keys sort by (class, pose, action): (0.1, 0), (0.1, 90 deg), (0.2, 0).
  CHECK(values[0].mean_return == Approx(6.0 + 0.5 * 7.5 + 0.25 * 10.0));
  CHECK(values[1].mean_return == Approx(7.5 + 0.5 * 10.0));
  CHECK(values[2].mean_return == Approx(10.0));
  CHECK(learner.episodes().size() == 1);
}

TEST_CASE("monte carlo: Q(s, a) is the mean of the returns of a pair", "[grip][monte_carlo]") {
  MonteCarloLearner<double> learner;
  learner.add_episode({{1, 0.5, 1.0, 4.0}});
  learner.add_episode({{1, 0.5, 1.0, 8.0}});
  learner.add_episode({{1, 0.5 + activesense::core::two_pi<double>, 1.0, 9.0}});  // the same pose, wrapped
  const auto values = learner.state_action_values();
  REQUIRE(values.size() == 1);
  CHECK(values[0].count == 3);
  CHECK(values[0].mean_return == Approx(7.0 - 3.0 * learner.parameters().cost(1.0) / 3.0));
}

TEST_CASE("monte carlo: bad episodes are rejected and record nothing", "[grip][monte_carlo]") {
  MonteCarloLearner<double> learner;
  CHECK_THROWS_AS(learner.add_episode({}), activesense::core::InvalidArgument);
  CHECK_THROWS_WITH(learner.add_episode({{0, 0.0, 0.0, 5.0}, {0, 0.0, 0.0, 11.0}}), Catch::Contains("rating"));
  CHECK_THROWS_AS(learner.add_episode({{0, std::nan(""), 0.0, 5.0}}), activesense::core::InvalidArgument);
  CHECK(learner.episodes().empty());
  CHECK(learner.state_action_values().empty());
  LearnerParameters<double> p;
  p.discount = 1.5;
  CHECK_THROWS_AS(MonteCarloLearner<double>(p), activesense::core::InvalidArgument);
}

namespace {

// Expected true reward of a learned policy over 360 true poses (one per degree), with the
// classifier's pose noise at decision time too.
template <typename Policy>
double expected_reward(const activesense::test::GripWorld& world, const Policy& choose) {
  double total = 0.0;
  for (int i = 0; i < 360; ++i) {
    const double pose = deg_to_rad(double(i));
    total += world.reward(pose, choose(pose));
  }
  return total / 360.0;
}

}  // namespace

TEST_CASE("monte carlo: the learning curve on a noisy judge reaches the oracle", "[grip][monte_carlo]") {
  activesense::test::GripWorld world;
  world.rating_noise = 1.5;                    // "subjective and therefore unstable"
  world.pose_noise_rad = deg_to_rad(5.0);      // the classifier's error
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);

  const double oracle = expected_reward(world, [&](double pose) { return world.oracle_action(pose); });
  double random = 0.0;
  for (int i = 0; i < 3600; ++i) random += world.reward(angle(rng), angle(rng));
  random /= 3600.0;

  for (auto handling : {CostHandling::in_returns, CostHandling::decoupled}) {
    LearnerParameters<double> p;
    p.cost = world.cost;
    p.cost_handling = handling;
    MonteCarloLearner<double> learner(p);
    std::vector<double> rms_errors;
    int episodes = 0;
    for (int target : {50, 200, 1000}) {
      for (; episodes < target; ++episodes) learner.add_episode({world.trial(angle(rng), rng)});
      // Regression error of the rating part against the truth, on a 1-degree grid.
      const auto q = learner.action_value();
      double squared = 0.0;
      int supported = 0;
      for (int i = 0; i < 360; ++i) {
        const double theta = deg_to_rad(double(i));
        const auto e = q.pose_value(0, theta);
        if (!e.ok()) continue;
        const double truth = handling == CostHandling::decoupled ? world.rating(theta) : world.rating(theta) - 0.25;
        squared += (e.value - truth) * (e.value - truth);
        ++supported;
      }
      rms_errors.push_back(std::sqrt(squared / std::max(1, supported)));
    }
    const auto policy = learner.policy();
    const double greedy = expected_reward(world, [&](double pose) {
      const auto d = policy.decide({0, pose});
      return d.ok() ? d.action_rad : 0.0;
    });
    INFO(to_string(handling) << ": regression RMS error after 50/200/1000 episodes " << rms_errors[0] << " / "
                             << rms_errors[1] << " / " << rms_errors[2] << "; expected reward greedy " << greedy
                             << ", oracle " << oracle << ", random " << random);
    CHECK(rms_errors[1] < rms_errors[0]);
    CHECK(rms_errors[2] < rms_errors[1]);
    CHECK(greedy >= 0.95 * oracle);
    CHECK(greedy > random + 2.0);
  }
}

TEST_CASE("monte carlo: leave-one-out cross-validation picks a width that fits", "[grip][monte_carlo]") {
  activesense::test::GripWorld world;
  world.rating_noise = 1.0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);
  MonteCarloLearner<double> learner;
  for (int i = 0; i < 1500; ++i) learner.add_episode({world.trial(angle(rng), rng)});
  const std::vector<double> candidates{deg_to_rad(0.5), deg_to_rad(2.0), deg_to_rad(5.0), deg_to_rad(10.0),
                                       deg_to_rad(40.0), deg_to_rad(90.0)};
  const auto pairs = learner.state_action_values();
  const auto scores = learner.choose_width_by_cross_validation(candidates);
  REQUIRE(scores.size() == candidates.size());
  // Each score is the leave-one-out error computed by brute force: every pair predicted from all
  // the others, by the kernel truncated where its weight falls below the floor (every pair within
  // D sqrt(-ln eps)), scored where the others' weight exceeds 1e-6.
  const double reach = std::sqrt(-std::log(learner.parameters().kernel.weight_floor));
  // The value regressed for a pair: its mean return, with its own action's cost added back when
  // the cost is decoupled (the default).
  REQUIRE(learner.parameters().cost_handling == CostHandling::decoupled);
  const auto learned = [&](const auto& pair) { return pair.mean_return + learner.parameters().cost(pair.action_rad); };
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    INFO("width " << activesense::core::rad_to_deg(candidates[c]) << " degrees");
    REQUIRE(scores[c].width_rad == candidates[c]);
    double squared = 0.0;
    std::size_t scored = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      double weighted = 0.0, weight = 0.0;
      for (std::size_t j = 0; j < pairs.size(); ++j) {
        const double x = activesense::core::circular_difference(pairs[i].pose_rad + pairs[i].action_rad,
                                                                pairs[j].pose_rad + pairs[j].action_rad) / candidates[c];
        if (j == i || std::abs(x) > reach) continue;
        weighted += std::exp(-x * x) * learned(pairs[j]);
        weight += std::exp(-x * x);
      }
      if (!(weight > 1e-6)) continue;
      squared += (weighted / weight - learned(pairs[i])) * (weighted / weight - learned(pairs[i]));
      ++scored;
    }
    REQUIRE(scored > 0);
    CHECK(scores[c].scored == scored);
    CHECK(scores[c].mean_squared_error == Approx(squared / double(scored)).epsilon(1e-9));
  }
  // The learner keeps the width of the smallest error.
  const double chosen = learner.parameters().kernel.width_rad;
  const auto best = std::min_element(scores.begin(), scores.end(), [](const auto& a, const auto& b) {
    return a.mean_squared_error < b.mean_squared_error;
  });
  CHECK(chosen == best->width_rad);
  // Far too narrow (noise) and far too wide (the two grip peaks blur into one) both lose.
  CHECK(chosen > deg_to_rad(0.5));
  CHECK(chosen < deg_to_rad(40.0));
  CHECK_THROWS_AS(learner.choose_width_by_cross_validation({}), activesense::core::InvalidArgument);
}

TEST_CASE("monte carlo: cross-validation scores a float learner as a double one", "[grip][monte_carlo]") {
  // A sparse log (50 pairs), where a narrow kernel gives each pair little weight from the others:
  // removing the pair's own weight by W - 1 in float would leave few digits (6 % off at 0.5
  // degrees). The same float-representable trials for both learners.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);
  std::normal_distribution<double> noise(0.0, 1.0);
  MonteCarloLearner<float> in_float;
  MonteCarloLearner<double> in_double;
  for (int i = 0; i < 50; ++i) {
    const float pose = float(angle(rng)), action = float(angle(rng));
    const float rating = float(std::clamp(5.0 + 4.0 * std::cos(2.0 * (double(pose) + action)) + noise(rng), 0.0, 10.0));
    in_float.add_episode({{0, pose, action, rating}});
    in_double.add_episode({{0, double(pose), double(action), double(rating)}});
  }
  const std::vector<double> widths{deg_to_rad(0.3), deg_to_rad(0.5), deg_to_rad(1.0), deg_to_rad(2.0), deg_to_rad(5.0)};
  const auto a = in_float.choose_width_by_cross_validation(std::vector<float>(widths.begin(), widths.end()));
  const auto b = in_double.choose_width_by_cross_validation(widths);
  for (std::size_t i = 0; i < widths.size(); ++i) {
    INFO("width " << activesense::core::rad_to_deg(widths[i]) << " degrees: float " << a[i].mean_squared_error
                  << " (" << a[i].scored << " scored), double " << b[i].mean_squared_error << " (" << b[i].scored
                  << ")");
    CHECK(a[i].scored == b[i].scored);
    // The float learner's resulting poses are rounded to float (3e-7 rad): 1e-3 relative.
    CHECK(double(a[i].mean_squared_error) == Approx(b[i].mean_squared_error).epsilon(1e-3));
  }
}
