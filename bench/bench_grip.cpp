// grip/ microbenchmarks: one evaluation of Q^ (eq. (12)) and one policy decision (eq. (15))
// for N = 100 .. 100,000 collected samples, against the exact, untruncated sum over all samples
// in the same binary (BM_Peer_ExactSum), on the same samples.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "activesense/grip/monte_carlo.hpp"

namespace {

namespace grip = activesense::grip;
using activesense::core::deg_to_rad;
using activesense::core::two_pi;

// N one-step episodes of the paper's training: random pose, random action, a rating peaked at
// the grip directions 90 and 270 degrees plus judge noise.
grip::MonteCarloLearner<double> learner_with(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, two_pi<double>);
  std::normal_distribution<double> noise(0.0, 1.0);
  grip::MonteCarloLearner<double> learner;
  for (std::size_t i = 0; i < n; ++i) {
    const double pose = angle(rng), action = angle(rng);
    const double d = std::min(activesense::core::circular_distance(pose + action, deg_to_rad(90.0)),
                              activesense::core::circular_distance(pose + action, deg_to_rad(270.0)));
    const double rating = std::clamp(10.0 * std::exp(-d * d / (2 * 0.19)) + noise(rng), 0.0, 10.0);
    learner.add_episode({{0, pose, action, rating}});
  }
  return learner;
}

void BM_KernelQ_Eval(benchmark::State& state) {
  const auto q = learner_with(std::size_t(state.range(0))).action_value();
  double pose = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q({0, pose}, 1.1));
    pose += 0.001;
  }
}

void BM_Peer_ExactSum(benchmark::State& state) {
  const auto q = learner_with(std::size_t(state.range(0))).action_value();
  double pose = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.regression().evaluate_exact(0, pose + 1.1));
    pose += 0.001;
  }
}

void BM_Policy_Decide(benchmark::State& state) {
  const auto policy = learner_with(std::size_t(state.range(0))).policy();
  double pose = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(policy.decide({0, pose}));
    pose += 0.001;
  }
}

}  // namespace

BENCHMARK(BM_KernelQ_Eval)->RangeMultiplier(10)->Range(100, 100000);
BENCHMARK(BM_Peer_ExactSum)->RangeMultiplier(10)->Range(100, 100000);
BENCHMARK(BM_Policy_Decide)->RangeMultiplier(10)->Range(100, 100000);

BENCHMARK_MAIN();
