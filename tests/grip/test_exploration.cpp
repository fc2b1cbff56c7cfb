#include "activesense/grip/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "activesense/estimation/consistency.hpp"
#include "activesense/grip/monte_carlo.hpp"

using activesense::core::two_pi;
using activesense::grip::epsilon_greedy_action;
using activesense::grip::uniform_action;

namespace {

// Kolmogorov-Smirnov distance of the sample from the uniform distribution on [0, 2 pi).
template <typename S>
double ks_distance_from_uniform(std::vector<S> angles) {
  std::sort(angles.begin(), angles.end());
  const double n = double(angles.size());
  double d = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double f = double(angles[i]) / two_pi<double>;
    d = std::max({d, double(i + 1) / n - f, f - double(i) / n});
  }
  return d;
}

// Pearson's chi-square statistic of the counts in `bins` equal sectors of the circle against
// the uniform expectation.
template <typename S>
double chi_square_from_uniform(const std::vector<S>& angles, int bins) {
  std::vector<double> counts(std::size_t(bins), 0.0);
  for (S a : angles) counts[std::min(std::size_t(bins) - 1, std::size_t(double(a) / two_pi<double> * bins))] += 1.0;
  const double expected = double(angles.size()) / bins;
  double x2 = 0.0;
  for (double c : counts) x2 += (c - expected) * (c - expected) / expected;
  return x2;
}

// Checks that the angles look uniform on [0, 2 pi), each statistic against the bound a uniform
// sample exceeds with probability 1e-4 (so that a fixed seed fails with a real change, not by
// chance): the KS distance D, sqrt(n) D being asymptotically Kolmogorov, P(sqrt(n) D > x) ~
// 2 exp(-2 x^2), so D < sqrt(ln(2 / 1e-4) / 2) / sqrt(n) = 2.23 / sqrt(n); and Pearson's X^2
// over 36 sectors, ~ chi2(35), below its 1 - 1e-4 quantile (74.9). For n = 8000 a density
// 1 + 0.3 cos(theta) exceeds both (D 0.048 against 0.025, X^2 about 395); half the circle, by far.
template <typename S>
void check_uniform_on_circle(const std::vector<S>& angles) {
  const double d = ks_distance_from_uniform(angles), x2 = chi_square_from_uniform(angles, 36);
  INFO(angles.size() << " angles: KS distance " << d << ", chi-square " << x2);
  CHECK(d < std::sqrt(std::log(2.0 / 1e-4) / 2.0) / std::sqrt(double(angles.size())));
  CHECK(x2 < activesense::estimation::chi_square_quantile(1.0 - 1e-4, 35));
}

// A policy that has learned class 0: one rated trial, so its greedy action is a fixed angle.
template <typename S>
activesense::grip::GripPolicy<S> one_trial_policy() {
  activesense::grip::MonteCarloLearner<S> learner;
  learner.add_episode({{0, S(0), S(1), S(10)}});
  return learner.policy();
}

}  // namespace

TEMPLATE_TEST_CASE("exploration: uniform actions are uniform on the circle, deterministically per seed",
                   "[grip][exploration]", float, double) {
  using S = TestType;
  std::mt19937_64 a(9), b(9);
  std::vector<S> actions;
  for (int i = 0; i < 8000; ++i) {
    const S x = uniform_action<S>(a);
    REQUIRE(x == uniform_action<S>(b));
    REQUIRE(x >= S(0));
    REQUIRE(x < two_pi<S>);
    actions.push_back(x);
  }
  check_uniform_on_circle(actions);
}

TEMPLATE_TEST_CASE("exploration: epsilon-greedy explores with probability epsilon, uniformly", "[grip][exploration]",
                   float, double) {
  using S = TestType;
  const auto policy = one_trial_policy<S>();
  const auto greedy = policy.decide({0, S(0)});
  REQUIRE(greedy.ok());
  std::mt19937_64 rng(1);
  // epsilon 0 and 1: always the policy's action, or never.
  for (int i = 0; i < 1000; ++i) REQUIRE(epsilon_greedy_action(policy, {0, S(0)}, S(0), rng) == greedy.action_rad);
  for (int i = 0; i < 1000; ++i) REQUIRE(epsilon_greedy_action(policy, {0, S(0)}, S(1), rng) != greedy.action_rad);
  // Intermediate epsilon: an explored action differs from the greedy one (a uniform draw equals
  // it with probability 0), so the number explored in n draws is Binomial(n, epsilon). Within
  // 4 standard deviations sqrt(n epsilon (1 - epsilon)) (false alarm 6e-5 for any seed); reading
  // epsilon as 1 - epsilon would explore 14000 instead of 6000 at 0.3, 123 sd off, and a bias of
  // 0.02 in the coin is 5.7 sd at 0.5.
  const int n = 20000;
  for (const double epsilon : {0.1, 0.3, 0.5, 0.8}) {
    std::vector<S> explored;
    for (int i = 0; i < n; ++i) {
      const S a = epsilon_greedy_action(policy, {0, S(0)}, S(epsilon), rng);
      REQUIRE(a >= S(0));
      REQUIRE(a < two_pi<S>);
      if (a != greedy.action_rad) explored.push_back(a);
    }
    const double sd = std::sqrt(n * epsilon * (1.0 - epsilon));
    INFO("epsilon " << epsilon << ": explored " << explored.size() << " of " << n << ", expected " << n * epsilon
                    << " +- " << sd);
    CHECK(std::abs(double(explored.size()) - n * epsilon) < 4.0 * sd);
    // The explored actions are uniform on the circle, not clustered around the greedy one.
    check_uniform_on_circle(explored);
  }
}

TEMPLATE_TEST_CASE("exploration: a state the policy knows nothing about is explored uniformly", "[grip][exploration]",
                   float, double) {
  using S = TestType;
  const auto policy = one_trial_policy<S>();
  REQUIRE_FALSE(policy.decide({5, S(0)}).ok());
  std::mt19937_64 rng(2);
  std::vector<S> actions;
  for (int i = 0; i < 4000; ++i) actions.push_back(epsilon_greedy_action(policy, {5, S(0)}, S(0), rng));
  check_uniform_on_circle(actions);
}

TEMPLATE_TEST_CASE("exploration: epsilon outside [0, 1] or not finite is rejected", "[grip][exploration]", float,
                   double) {
  using S = TestType;
  const auto policy = one_trial_policy<S>();
  std::mt19937_64 rng(3);
  for (const S epsilon : {std::numeric_limits<S>::quiet_NaN(), S(-0.01), S(1.01), -std::numeric_limits<S>::infinity(),
                          std::numeric_limits<S>::infinity()}) {
    INFO("epsilon " << epsilon);
    CHECK_THROWS_AS(epsilon_greedy_action(policy, {0, S(0)}, epsilon, rng), activesense::core::InvalidArgument);
    CHECK_THROWS_WITH(epsilon_greedy_action(policy, {0, S(0)}, epsilon, rng), Catch::Contains("epsilon must lie in [0, 1]"));
  }
  CHECK_NOTHROW(epsilon_greedy_action(policy, {0, S(0)}, S(0), rng));
  CHECK_NOTHROW(epsilon_greedy_action(policy, {0, S(0)}, S(1), rng));
}
