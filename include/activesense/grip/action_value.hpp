#pragma once
/// \file
/// The action-value function Q^(s, a) of eq. (10) and (12) with the movement cost of eq. (8),
/// in two ways of handling the cost:
/// - `in_returns`, the literal reading of eq. (8) with (12): the learned values are returns that
///   already contain the cost of the action that produced them, Q^(s, a) = NW[R](theta(s, a)).
///   Q^ then depends on the resulting pose alone, so every decision lands on the same grip
///   angle whatever the classified pose: it cannot choose the closer of two equally good sides.
/// - `decoupled`, the default, the reading that does what the paper reports ("the gripping
///   system chooses the closer one", section 3.3): the learned values are the returns with the
///   producing action's own cost added back, a function of the resulting pose alone; the cost of
///   the queried action is subtracted analytically, Q^(s, a) = NW[R + cost(a')](theta(s, a)) -
///   cost(a). The cost's slope also shifts the chosen grip slightly toward less movement (the
///   paper's Fig. 9 and its planning bias of -1.52 degrees).

#include <string_view>

#include "activesense/grip/kernel_q.hpp"
#include "activesense/grip/movement_cost.hpp"

namespace activesense::grip {

/// How the movement cost enters the learned action values.
enum class CostHandling { in_returns, decoupled };

constexpr std::string_view to_string(CostHandling handling) {
  return handling == CostHandling::in_returns ? "in_returns" : "decoupled";
}

/// The state of eq. (7): the object's class and its pose phi relative to the robot, radians.
template <typename Scalar>
struct GripState {
  int object_class = 0;
  Scalar pose_rad = Scalar(0);
};

/// Eq. (13): theta(s, a) = (phi + delta phi) mod 2 pi, the pose after the move.
template <typename Scalar>
Scalar resulting_pose(const GripState<Scalar>& s, Scalar action_rad) {
  return core::wrap_two_pi(s.pose_rad + action_rad);
}

/// Q^(s, a) over a kernel regression of the collected values. Immutable; safe to share.
template <typename Scalar>
class ActionValueFunction {
 public:
  ActionValueFunction(KernelRegression<Scalar> regression, MovementCost<Scalar> cost, CostHandling handling)
      : regression_(std::move(regression)), cost_(cost), handling_(handling) {
    cost_.validate();
  }

  /// Q^(s, a), with the regression's truncation bound and status.
  Estimate<Scalar> operator()(const GripState<Scalar>& s, Scalar action_rad) const {
    Estimate<Scalar> e = regression_.evaluate(s.object_class, resulting_pose(s, action_rad));
    if (e.ok() && handling_ == CostHandling::decoupled) e.value -= cost_(action_rad);
    return e;
  }

  /// The part of Q^ that depends on the resulting pose only, evaluated at theta.
  Estimate<Scalar> pose_value(int object_class, Scalar theta_rad) const {
    return regression_.evaluate(object_class, theta_rad);
  }

  /// The part of Q^ that depends on the action only (zero when the cost is in the returns).
  Scalar action_term(Scalar action_rad) const {
    return handling_ == CostHandling::decoupled ? -cost_(action_rad) : Scalar(0);
  }

  const KernelRegression<Scalar>& regression() const { return regression_; }
  const MovementCost<Scalar>& cost() const { return cost_; }
  CostHandling handling() const { return handling_; }

 private:
  KernelRegression<Scalar> regression_;
  MovementCost<Scalar> cost_;
  CostHandling handling_;
};

}  // namespace activesense::grip
