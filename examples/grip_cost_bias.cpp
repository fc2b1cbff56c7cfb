// grip_cost_bias: the paper's Fig. 9 and its planning bias, measured for both ways of handling
// the movement cost (grip/action_value.hpp). The robot is trained as in section 3.1: placed in
// front of the object, whose pose the classifier reports around 38 degrees (uniform +-20),
// random actions, a noisy judge rating 0..10 that falls off with the angle to the nearest grip
// direction (90 or 270 degrees). Then the policy plans from 38 degrees (the training poses) and
// from 140 degrees (outside them). Prints the planned grip angles beside the true optimum of
// rating - cost; --csv writes the Fig. 9 curves for m = --plot-m.
//
//   grip_cost_bias [--seed N] [--episodes N] [--csv FILE] [--plot-m M]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <CLI/CLI.hpp>

#include "activesense/grip.hpp"
#include "program.hpp"

namespace grip = activesense::grip;
using activesense::core::deg_to_rad;
using activesense::core::rad_to_deg;
using activesense::core::wrap_two_pi;

namespace {

double true_rating(double theta) {
  const double d = std::min(activesense::core::circular_distance(theta, deg_to_rad(90.0)),
                            activesense::core::circular_distance(theta, deg_to_rad(270.0)));
  const double sigma = deg_to_rad(25.0);
  return 10.0 * std::exp(-d * d / (2.0 * sigma * sigma));
}

grip::MonteCarloLearner<double> train(double m, grip::CostHandling handling, int episodes, std::uint64_t seed) {
  grip::LearnerParameters<double> p;
  p.cost.weight = m;
  p.cost_handling = handling;
  grip::MonteCarloLearner<double> learner(p);
  std::mt19937_64 rng(seed);  // the same data for both handlings
  std::uniform_real_distribution<double> spread(-20.0, 20.0);
  std::normal_distribution<double> judge(0.0, 1.0);
  for (int i = 0; i < episodes; ++i) {
    const double pose = deg_to_rad(38.0 + spread(rng));
    const double action = grip::uniform_action<double>(rng);
    const double rating = std::clamp(true_rating(pose + action) + judge(rng), 0.0, 10.0);
    learner.add_episode({{0, pose, action, rating}});
  }
  return learner;
}

double optimum_grip_deg(double pose, double m) {
  const grip::MovementCost<double> cost{m, 10.0};
  double best = 0.0, value = -1e300;
  for (int i = 0; i < 360000; ++i) {
    const double a = deg_to_rad(0.001 * i);
    const double v = true_rating(pose + a) - cost(a);
    // Ties (m = 0: both grip directions rate 10) go to the smaller movement.
    if (v > value + 1e-12 || (v > value - 1e-12 && cost.weight == 0.0 &&
                              activesense::core::circular_distance(a, 0.0) < activesense::core::circular_distance(best, 0.0))) {
      value = v;
      best = a;
    }
  }
  return rad_to_deg(wrap_two_pi(pose + best));
}

double planned_grip_deg(const grip::GripPolicy<double>& policy, double pose) {
  const auto d = policy.decide({0, pose});
  return d.ok() ? rad_to_deg(wrap_two_pi(pose + d.action_rad)) : std::nan("");
}

int run(int argc, char** argv) {
  CLI::App app{"Planning bias of the movement cost (the paper's Fig. 9), both cost handlings"};
  std::uint64_t seed = 1;
  int episodes = 3000;
  std::string csv;
  double plot_m = 0.5;
  app.add_option("--seed", seed, "random seed");
  app.add_option("--episodes", episodes, "training episodes")->check(CLI::Range(10, 1000000));
  app.add_option("--csv", csv, "write the Fig. 9 curves (action, rating, Q^ both ways) to this file");
  app.add_option("--plot-m", plot_m, "cost weight m of the curves")->check(CLI::Range(0.0, 1.0));
  if (const auto status = program::parse(app, argc, argv)) return *status;

  std::printf("grip_cost_bias: %d episodes, training poses 38 +- 20 deg, judge noise sd 1, seed %llu\n", episodes,
              static_cast<unsigned long long>(seed));
  std::printf("planned grip angle (pose + action), degrees; the ideal grip is at 90\n");
  std::printf("%5s | %10s %10s %10s | %10s %10s %10s\n", "m", "38: paper", "decoupled", "optimum", "140: paper",
              "decoupled", "optimum");
  for (double m : {0.0, 0.1, 0.2, 0.5, 1.0}) {
    const auto paper = train(m, grip::CostHandling::in_returns, episodes, seed).policy();
    const auto decoupled = train(m, grip::CostHandling::decoupled, episodes, seed).policy();
    const double near = deg_to_rad(38.0), far = deg_to_rad(140.0);
    std::printf("%5.2f | %10.2f %10.2f %10.2f | %10.2f %10.2f %10.2f\n", m, planned_grip_deg(paper, near),
                planned_grip_deg(decoupled, near), optimum_grip_deg(near, m), planned_grip_deg(paper, far),
                planned_grip_deg(decoupled, far), optimum_grip_deg(far, m));
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    const auto paper = train(plot_m, grip::CostHandling::in_returns, episodes, seed).action_value();
    const auto decoupled = train(plot_m, grip::CostHandling::decoupled, episodes, seed).action_value();
    const grip::MovementCost<double> cost{plot_m, 10.0};
    const grip::GripState<double> s{0, deg_to_rad(38.0)};
    out << "action_deg,rating,rating_minus_cost,q_paper,q_decoupled\n";
    for (int i = 0; i < 360; ++i) {
      const double a = deg_to_rad(double(i));
      out << i << "," << true_rating(s.pose_rad + a) << "," << true_rating(s.pose_rad + a) - cost(a) << ","
          << paper(s, a).value << "," << decoupled(s, a).value << "\n";
    }
    std::printf("wrote %s (m = %.2f)\n", csv.c_str(), plot_m);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("grip_cost_bias", [&] { return run(argc, argv); });
}
