#pragma once
// Test support: a synthetic grip world with a known optimum, like the paper's bottle: ideal
// grips at 90 and 270 degrees, ratings falling off with the angular error (Gaussian, sigma 25
// degrees), a noisy judge and a noisy pose classifier.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "activesense/core/angles.hpp"
#include "activesense/grip/monte_carlo.hpp"

namespace activesense::test {

struct GripWorld {
  double sigma_rad = core::deg_to_rad(25.0);
  double rating_noise = 0.0;       // sd of the judge's rating
  double pose_noise_rad = 0.0;     // sd of the classifier's pose
  grip::MovementCost<double> cost{0.1, 10.0};

  // The true rating of gripping at resulting pose theta.
  double rating(double theta_rad) const {
    const double d = std::min(core::circular_distance(theta_rad, core::deg_to_rad(90.0)),
                              core::circular_distance(theta_rad, core::deg_to_rad(270.0)));
    return 10.0 * std::exp(-d * d / (2.0 * sigma_rad * sigma_rad));
  }

  // The true expected reward of an action from a true pose.
  double reward(double true_pose_rad, double action_rad) const {
    return rating(true_pose_rad + action_rad) - cost(action_rad);
  }

  // The oracle: the best action from a true pose, by a 0.01 degree search.
  double oracle_action(double true_pose_rad) const {
    double best = 0.0, best_value = -1e300;
    for (int i = 0; i < 36000; ++i) {
      const double a = core::deg_to_rad(0.01 * i);
      const double v = reward(true_pose_rad, a);
      if (v > best_value) {
        best_value = v;
        best = a;
      }
    }
    return best;
  }

  // One training episode of the paper: classify (noisy pose), random action, judge (noisy rating).
  template <typename Rng>
  grip::GripStep<double> trial(double true_pose_rad, Rng& rng) const {
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> angle(0.0, core::two_pi<double>);
    const double action = angle(rng);
    const double judged = std::clamp(rating(true_pose_rad + action) + rating_noise * normal(rng), 0.0, 10.0);
    return {0, core::wrap_two_pi(true_pose_rad + pose_noise_rad * normal(rng)), action, judged};
  }
};

}  // namespace activesense::test
