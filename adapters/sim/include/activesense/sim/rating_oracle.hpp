#pragma once
/// \file
/// The judge of the grip-training phase (section 3.1): the paper's human rated each trial 0..10,
/// "subjective and therefore unstable". The oracle rates the true angle between the gripper's
/// direction and the nearest grippable direction: 10 exp(-e^2 / (2 width^2)) plus Gaussian noise,
/// rounded and clamped to 0..10.

#include <algorithm>
#include <cmath>
#include <random>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/sim/world.hpp"

namespace activesense::sim {

/// The rating oracle. Stateless apart from its parameters; the generator is passed in.
struct RatingOracle {
  double width_rad = core::deg_to_rad(25.0);  ///< how fast the rating falls off the grip direction
  double noise_sd = 1.0;                      ///< the judge's instability, rating points

  /// The rating of the robot's current position around the object.
  template <typename Rng>
  int rate(const World& world, Rng& rng) const {
    core::require_positive("width_rad", width_rad);
    core::require(noise_sd >= 0.0 && std::isfinite(noise_sd), "noise_sd", noise_sd, "must be non-negative");
    const double e = world.truth().grip_angle_error_rad / width_rad;
    const double noise = noise_sd > 0.0 ? std::normal_distribution<double>(0.0, noise_sd)(rng) : 0.0;
    return int(std::clamp(std::lround(10.0 * std::exp(-0.5 * e * e) + noise), 0L, 10L));
  }
};

}  // namespace activesense::sim
