#pragma once
/// \file
/// The judge of the grip-training phase (section 3.1): the paper's human rated each trial 0..10,
/// a rating "subjective and therefore unstable; reinforcement learning can cope with such input"
/// (issue #19, item 6). The judge rates the true angle e between the gripper's direction and the
/// nearest grippable direction, as the judge of one session sees it: the grippable direction off
/// by a bias b_a and the whole scale by a bias b_r, both drawn once per session, plus noise per
/// rating, rounded and clamped to 0..10:
///   rating = 10 exp(-(e - b_a)^2 / (2 width^2)) + b_r + n,  n ~ N(0, noise_sd),
/// and with probability wrong_rating_probability a wrong rating instead, uniform on 0..10 (a
/// trial mixed up, a key mistyped).

#include <algorithm>
#include <cmath>
#include <random>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/sim/world.hpp"

namespace activesense::sim {

/// How the judge rates. Plain value type with documented defaults.
struct RatingOracleParameters {
  double width_rad = core::deg_to_rad(25.0);  ///< how fast the rating falls off the grip direction
  double noise_sd = 1.0;                      ///< the judge's instability per rating, rating points
  double rating_bias_sd = 1.0;                ///< per session: a generous or a strict judge, rating points
  double angle_bias_sd_rad = core::deg_to_rad(3.0);  ///< per session: where the judge sees the best grip
  double wrong_rating_probability = 0.05;     ///< a rating that has nothing to do with the trial

  /// The judge of an ideal oracle: no noise, no bias, no wrong ratings.
  static RatingOracleParameters ideal() { return {core::deg_to_rad(25.0), 0.0, 0.0, 0.0, 0.0}; }
  void validate() const {
    core::require_positive("width_rad", width_rad);
    for (const auto& [name, value] : {std::pair{"noise_sd", noise_sd}, {"rating_bias_sd", rating_bias_sd},
                                      {"angle_bias_sd_rad", angle_bias_sd_rad}}) {
      core::require(std::isfinite(value) && value >= 0.0, name, value, "must be finite and non-negative");
    }
    core::require(wrong_rating_probability >= 0.0 && wrong_rating_probability <= 1.0, "wrong_rating_probability",
                  wrong_rating_probability, "must be in [0, 1]");
  }
};

/// The judge of one training session: the session's biases are drawn at construction. The
/// generators are passed in; not thread-safe only through them.
class RatingOracle {
 public:
  template <typename Rng>
  RatingOracle(const RatingOracleParameters& parameters, Rng& rng) : parameters_(parameters) {
    parameters_.validate();
    std::normal_distribution<double> unit(0.0, 1.0);
    rating_bias_ = parameters_.rating_bias_sd * unit(rng);
    angle_bias_rad_ = parameters_.angle_bias_sd_rad * unit(rng);
  }

  const RatingOracleParameters& parameters() const { return parameters_; }
  double rating_bias() const { return rating_bias_; }
  double angle_bias_rad() const { return angle_bias_rad_; }

  /// The rating of the robot's current position around the object.
  template <typename Rng>
  int rate(const World& world, Rng& rng) const {
    return rate_error(world.truth().grip_angle_error_rad, rng);
  }

  /// The rating of a trial that ended `grip_angle_error_rad` off the nearest grippable direction
  /// (throws core::InvalidArgument when it is not finite).
  template <typename Rng>
  int rate_error(double grip_angle_error_rad, Rng& rng) const {
    core::require(std::isfinite(grip_angle_error_rad), "grip_angle_error_rad", grip_angle_error_rad, "must be finite");
    if (parameters_.wrong_rating_probability > 0.0 &&
        std::bernoulli_distribution(parameters_.wrong_rating_probability)(rng)) {
      return std::uniform_int_distribution<int>(0, 10)(rng);
    }
    const double e = core::wrap_pi(grip_angle_error_rad - angle_bias_rad_) / parameters_.width_rad;
    const double noise =
        parameters_.noise_sd > 0.0 ? std::normal_distribution<double>(0.0, parameters_.noise_sd)(rng) : 0.0;
    return int(std::clamp(std::lround(10.0 * std::exp(-0.5 * e * e) + rating_bias_ + noise), 0L, 10L));
  }

 private:
  RatingOracleParameters parameters_;
  double rating_bias_ = 0.0, angle_bias_rad_ = 0.0;
};

}  // namespace activesense::sim
