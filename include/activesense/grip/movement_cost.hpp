#pragma once
/// \file
/// The movement cost of eq. (8) of the paper: a move of delta phi on the circle around the
/// object costs m * MAX * (shorter way round) / 360 degrees, subtracted from each reward, so
/// that of two equally good grip directions the closer one wins.

#include <cmath>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"

namespace activesense::grip {

/// Eq. (8): the movement cost and the reward scale. Plain value type.
template <typename Scalar>
struct MovementCost {
  Scalar weight = Scalar(0.1);       ///< m in [0, 1]
  Scalar max_reward = Scalar(10);    ///< MAX: the best rating

  /// Throws core::InvalidArgument unless 0 <= weight <= 1 and max_reward > 0.
  void validate() const {
    core::require_in_range("weight", weight, Scalar(0), Scalar(1));
    core::require_positive("max_reward", max_reward);
  }

  /// m MAX min(delta, 2 pi - delta) / (2 pi) for a move of delta_phi_rad (any real; wrapped):
  /// finite, at most MAX / 2, for every finite MAX (the share of the circle is taken first).
  Scalar operator()(Scalar delta_phi_rad) const {
    const Scalar share = core::circular_distance(delta_phi_rad, Scalar(0)) / core::two_pi<Scalar>;
    return weight * max_reward * share;
  }
};

}  // namespace activesense::grip
