#pragma once
/// \file
/// Policy search, eq. (15) of the paper: pi(s) = argmax over a in [0, 2 pi) of Q^(s, a). The
/// action is one-dimensional and periodic, so a dense grid finds the global maximum
/// deterministically. The regression part of Q^ depends on the resulting pose alone: its
/// numerator and denominator sums, and their derivatives, are tabulated once per class on a
/// theta grid (step <= 1 degree), so that a decision reads the table at a = theta_j - phi
/// (exact truncated values at the nodes) and refines the best grid maxima by Brent's method on
/// the cubic Hermite interpolant of both sums between nodes. A decision therefore costs
/// O(grid), independent of the number of samples. The interpolation error is O((h/D)^4) for
/// grid step h and kernel width D (below 1e-4 of the value range for h = D/10, measured in
/// tests/grip/test_policy.cpp). Ties go to the smaller movement.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <boost/math/tools/minima.hpp>

#include "activesense/grip/action_value.hpp"

namespace activesense::grip {

/// Grid and refinement of the policy search. Plain value type.
template <typename Scalar>
struct PolicyParameters {
  int grid_points = 720;        ///< theta grid over [0, 2 pi): 720 is 0.5 degree; at least 360
  int refined_candidates = 2;   ///< local grid maxima refined by Brent
  /// Values closer than this (absolute) are ties: 1e-9 in double; in float, whose values of a
  /// few rating units are resolved to about 1e-6, 100 epsilon (1.2e-5).
  Scalar tie_tolerance = std::max(Scalar(1e-9), Scalar(100) * std::numeric_limits<Scalar>::epsilon());

  void validate() const {
    core::require(grid_points >= 360, "grid_points", grid_points, "must be at least 360 (1 degree)");
    core::require(refined_candidates >= 1, "refined_candidates", refined_candidates, "must be at least 1");
    core::require_non_negative("tie_tolerance", tie_tolerance);
  }
};

/// Why a decision has no action.
enum class DecisionStatus {
  ok,
  no_samples,   ///< nothing was learned for this class
  no_support,   ///< samples exist, but no action reaches a pose with kernel support
  not_finite,   ///< the pose was not finite
};

/// The chosen action (in [0, 2 pi)) and its value.
template <typename Scalar>
struct Decision {
  Scalar action_rad = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar value = std::numeric_limits<Scalar>::quiet_NaN();
  DecisionStatus status = DecisionStatus::not_finite;

  bool ok() const { return status == DecisionStatus::ok; }
};

/// The greedy policy of eq. (15) over an action-value function. Construction tabulates every
/// class (O(classes x grid x neighbours)); a decision then costs O(grid + refinement).
/// Immutable after construction; safe to share between threads.
template <typename Scalar>
class GripPolicy {
 public:
  GripPolicy(ActionValueFunction<Scalar> q, PolicyParameters<Scalar> parameters = {})
      : q_(std::move(q)), parameters_(parameters), step_(core::two_pi<Scalar> / Scalar(parameters.grid_points)) {
    parameters_.validate();
    for (int object_class : q_.regression().classes()) {
      std::vector<KernelSums<Scalar>> table(std::size_t(parameters_.grid_points));
      for (int j = 0; j < parameters_.grid_points; ++j) {
        table[std::size_t(j)] = q_.regression().sums(object_class, Scalar(j) * step_);
      }
      tables_.emplace(object_class, std::move(table));
    }
  }

  const ActionValueFunction<Scalar>& q() const { return q_; }

  /// pi(s): the action maximising Q^(s, .).
  Decision<Scalar> decide(const GripState<Scalar>& s) const {
    Decision<Scalar> d;
    if (!std::isfinite(s.pose_rad)) return d;
    const auto found = tables_.find(s.object_class);
    if (found == tables_.end()) {
      d.status = DecisionStatus::no_samples;
      return d;
    }
    const std::vector<KernelSums<Scalar>>& table = found->second;
    const int n = parameters_.grid_points;
    // Grid values Q(a_j) with a_j = theta_j - phi; NaN where the pose has no kernel support.
    const auto action_at = [&](int j) { return core::wrap_two_pi(Scalar(j) * step_ - s.pose_rad); };
    const auto grid_value = [&](int j) {
      const auto& k = table[std::size_t(j)];
      return k.weight > Scalar(0) ? k.finite_value(k.weighted / k.weight) + q_.action_term(action_at(j))
                                  : std::numeric_limits<Scalar>::quiet_NaN();
    };
    // Local maxima of the grid (NaN = no support), best first, ties to the smaller movement.
    std::vector<std::pair<Scalar, int>> maxima;
    for (int j = 0; j < n; ++j) {
      const Scalar v = grid_value(j);
      if (std::isnan(v)) continue;
      const Scalar left = grid_value((j + n - 1) % n), right = grid_value((j + 1) % n);
      if (!(left > v) && !(right > v)) maxima.emplace_back(v, j);
    }
    if (maxima.empty()) {
      d.status = DecisionStatus::no_support;
      return d;
    }
    const auto better = [&](const std::pair<Scalar, int>& a, const std::pair<Scalar, int>& b) {
      if (std::abs(a.first - b.first) > parameters_.tie_tolerance) return a.first > b.first;
      return movement(action_at(a.second)) < movement(action_at(b.second));
    };
    std::sort(maxima.begin(), maxima.end(), better);
    const std::size_t candidates = std::min<std::size_t>(maxima.size(), std::size_t(parameters_.refined_candidates));
    std::pair<Scalar, Scalar> best{-std::numeric_limits<Scalar>::infinity(), Scalar(0)};  // value, action
    for (std::size_t c = 0; c < candidates; ++c) {
      const Scalar centre = action_at(maxima[c].second);
      const auto [action, value] = refine(table, s, centre);
      const bool wins = value > best.first + parameters_.tie_tolerance ||
                        (std::abs(value - best.first) <= parameters_.tie_tolerance &&
                         movement(action) < movement(best.second));
      if (wins) best = {value, action};
    }
    d.action_rad = best.second;
    d.value = best.first;
    d.status = DecisionStatus::ok;
    return d;
  }

 private:
  static Scalar movement(Scalar action_rad) { return core::circular_distance(action_rad, Scalar(0)); }

  // Q^(s, a) between grid nodes: cubic Hermite interpolation of the numerator and denominator
  // sums, then their ratio, plus the action term. -infinity where a node lacks support.
  Scalar interpolated(const std::vector<KernelSums<Scalar>>& table, const GripState<Scalar>& s, Scalar action) const {
    const Scalar u = resulting_pose(s, action) / step_;
    const int j = std::min(int(u), parameters_.grid_points - 1);
    const Scalar t = u - Scalar(j);
    const auto& k0 = table[std::size_t(j)];
    const auto& k1 = table[std::size_t((j + 1) % parameters_.grid_points)];
    if (!(k0.weight > Scalar(0)) || !(k1.weight > Scalar(0))) return -std::numeric_limits<Scalar>::infinity();
    const Scalar t2 = t * t, t3 = t2 * t;
    const Scalar h00 = Scalar(2) * t3 - Scalar(3) * t2 + Scalar(1), h10 = (t3 - Scalar(2) * t2 + t) * step_;
    const Scalar h01 = Scalar(-2) * t3 + Scalar(3) * t2, h11 = (t3 - t2) * step_;
    const Scalar weighted = h00 * k0.weighted + h10 * k0.d_weighted + h01 * k1.weighted + h11 * k1.d_weighted;
    const Scalar weight = h00 * k0.weight + h10 * k0.d_weight + h01 * k1.weight + h11 * k1.d_weight;
    if (!(weight > Scalar(0))) return -std::numeric_limits<Scalar>::infinity();
    return k0.finite_value(weighted / weight) + q_.action_term(action);
  }

  // Brent's method on -Q^ over [centre - step, centre + step]; keeps the centre if no better.
  std::pair<Scalar, Scalar> refine(const std::vector<KernelSums<Scalar>>& table, const GripState<Scalar>& s,
                                   Scalar centre) const {
    const auto negative_q = [&](Scalar a) { return -interpolated(table, s, a); };
    const auto [action, negative_value] = boost::math::tools::brent_find_minima(
        negative_q, centre - step_, centre + step_, std::numeric_limits<Scalar>::digits / 2);
    const Scalar centre_value = -negative_q(centre);
    if (!(-negative_value > centre_value)) return {core::wrap_two_pi(centre), centre_value};
    return {core::wrap_two_pi(action), -negative_value};
  }

  ActionValueFunction<Scalar> q_;
  PolicyParameters<Scalar> parameters_;
  Scalar step_;
  std::map<int, std::vector<KernelSums<Scalar>>> tables_;  // per class: the kernel sums on the theta grid
};

}  // namespace activesense::grip
