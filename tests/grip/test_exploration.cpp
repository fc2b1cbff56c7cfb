#include "activesense/grip/exploration.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "activesense/grip/monte_carlo.hpp"

using activesense::core::two_pi;
using activesense::grip::epsilon_greedy_action;
using activesense::grip::uniform_action;

TEST_CASE("exploration: uniform actions cover the circle, deterministically per seed", "[grip][exploration]") {
  std::mt19937_64 a(9), b(9);
  int bins[8] = {};
  for (int i = 0; i < 8000; ++i) {
    const double x = uniform_action<double>(a);
    REQUIRE(x == uniform_action<double>(b));
    REQUIRE(x >= 0.0);
    REQUIRE(x < two_pi<double>);
    ++bins[int(x / two_pi<double> * 8)];
  }
  // 1000 expected per bin; 5 sigma of the binomial is about 150.
  for (int count : bins) CHECK(std::abs(count - 1000) < 150);
}

TEST_CASE("exploration: epsilon-greedy follows the policy or explores", "[grip][exploration]") {
  activesense::grip::MonteCarloLearner<double> learner;
  learner.add_episode({{0, 0.0, 1.0, 10.0}});
  const auto policy = learner.policy();
  std::mt19937_64 rng(1);
  const double greedy = policy.decide({0, 0.0}).action_rad;
  CHECK(epsilon_greedy_action(policy, {0, 0.0}, 0.0, rng) == greedy);
  int explored = 0;
  for (int i = 0; i < 1000; ++i) explored += epsilon_greedy_action(policy, {0, 0.0}, 1.0, rng) != greedy;
  CHECK(explored == 1000);
  // Unknown class: explore.
  const double x = epsilon_greedy_action(policy, {5, 0.0}, 0.0, rng);
  CHECK(x >= 0.0);
  CHECK(x < two_pi<double>);
  CHECK_THROWS_AS(epsilon_greedy_action(policy, {0, 0.0}, 1.5, rng), activesense::core::InvalidArgument);
}
