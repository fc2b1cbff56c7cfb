#pragma once
/// \file
/// Exploration during grip training (section 3.1 of the paper): the robot classifies the
/// object, performs a random action (a move on the circle by a uniformly drawn angle), and the
/// judge rates it. Epsilon-greedy exploration is offered as an option. Random generators are
/// passed in (no global state).

#include <random>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/grip/policy.hpp"

namespace activesense::grip {

/// A uniformly drawn action in [0, 2 pi): the paper's exploration.
template <typename Scalar, typename Rng>
Scalar uniform_action(Rng& rng) {
  std::uniform_real_distribution<Scalar> angle(Scalar(0), core::two_pi<Scalar>);
  return core::wrap_two_pi(angle(rng));
}

/// With probability epsilon a uniform action, otherwise the policy's; uniform also when the
/// policy has no decision for the state (nothing learned yet). Throws core::InvalidArgument for
/// epsilon outside [0, 1].
template <typename Scalar, typename Rng>
Scalar epsilon_greedy_action(const GripPolicy<Scalar>& policy, const GripState<Scalar>& state, Scalar epsilon, Rng& rng) {
  core::require_in_range("epsilon", epsilon, Scalar(0), Scalar(1));
  std::uniform_real_distribution<Scalar> coin(Scalar(0), Scalar(1));
  if (coin(rng) < epsilon) return uniform_action<Scalar>(rng);
  const auto decision = policy.decide(state);
  return decision.ok() ? decision.action_rad : uniform_action<Scalar>(rng);
}

}  // namespace activesense::grip
