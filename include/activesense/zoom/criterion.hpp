#pragma once
/// \file
/// The zoom criterion of eq. (3)-(5) and the classifier weight of eq. (16), in a unit-invariant
/// and sign-safe form.
///
/// For an observation with innovation covariance S = H P- H^T + R, the matrix determinant lemma
/// gives log|P+| = log|P-| - log|I + R^-1 H P- H^T| = log|P-| - (log|S| - log|R|): the
/// information gain g = log|S| - log|R| >= 0 needs only two small (4x4 or 2x2) determinants, and
/// it is dimensionless (both determinants are in pixels), so it does not change when the state
/// is in millimetres instead of metres. Eq. (5) becomes
///   E[log|P+|] = w1 log|P+(a)| + w2 log|P-| = log|P-| - w1 g(a),
/// so minimising eq. (5) is maximising the expected gain w1 g(a); with four cases (both, left
/// only, right only, none) it is w_both g_both + w_left g_left + w_right g_right.
///
/// The sign pitfall of eq. (16): in SI units log-determinants are negative, so multiplying the
/// eq. (5) criterion by w_c = 1000, as the paper writes (its criterion was positive in mm),
/// would make the penalised actions *more* attractive. Here the penalty divides the
/// non-negative expected gain: score(a) = E[g](a) / w_c(a), maximised, which penalises in every
/// unit system.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/core/gaussian.hpp"
#include "activesense/zoom/visibility.hpp"

namespace activesense::zoom {

/// log|S| - log|R| = log|P-| - log|P+|: the information an observation with innovation
/// covariance S and noise covariance R brings; not ok when either is not SPD.
template <typename Scalar, int M>
core::ScalarResult<Scalar> information_gain(const Eigen::Matrix<Scalar, M, M>& s, const Eigen::Matrix<Scalar, M, M>& r) {
  const auto log_s = core::log_det_spd(s);
  const auto log_r = core::log_det_spd(r);
  if (!log_s.ok()) return log_s;
  if (!log_r.ok()) return log_r;
  return {log_s.value - log_r.value, core::MatrixStatus::ok};
}

/// The information gains of the three cases that bring an observation.
template <typename Scalar>
struct CaseGains {
  Scalar both = Scalar(0);   ///< both cameras: the 4-D observation
  Scalar left = Scalar(0);   ///< the left camera alone: (uL, vL)
  Scalar right = Scalar(0);  ///< the right camera alone: (uR, vR)
};

/// Which cases count as an observation.
enum class VisibilityCases {
  paper,  ///< eq. (5): both cameras or nothing (one camera counts as no observation)
  four,   ///< both, left only, right only, none: each with its own posterior
};

/// The expected information gain E[g](a) = log|P-| - E[log|P+|] of an action.
template <typename Scalar>
Scalar expected_information_gain(const Visibility<Scalar>& v, const CaseGains<Scalar>& g, VisibilityCases cases) {
  if (cases == VisibilityCases::paper) return v.both * g.both;
  return v.both * g.both + v.left_only * g.left + v.right_only * g.right;
}

/// Eq. (5): the expected posterior log-determinant, from the prior's and the expected gain.
template <typename Scalar>
Scalar expected_posterior_log_det(Scalar prior_log_det, Scalar expected_gain) {
  return prior_log_det - expected_gain;
}

/// Eq. (16): the classifier weight w_c. When a classification is pending, actions whose left
/// zoom differs from the classifier's preferred motor position by more than the tolerance get
/// weight `penalty` (the paper's 1000); otherwise 1. Plain value type.
template <typename Scalar>
struct ClassifierWeight {
  bool pending = false;
  Scalar preferred_left_position = Scalar(0);
  Scalar tolerance = Scalar(0);
  Scalar penalty = Scalar(1000);

  void validate() const {
    core::require_finite("preferred_left_position", preferred_left_position);
    core::require_non_negative("tolerance", tolerance);
    core::require(penalty >= Scalar(1) && std::isfinite(penalty), "penalty", penalty, "must be finite and >= 1");
  }

  Scalar operator()(Scalar left_position) const {
    return pending && std::abs(left_position - preferred_left_position) > tolerance ? penalty : Scalar(1);
  }
};

/// The score the planner maximises: E[g](a) / w_c(a).
template <typename Scalar>
Scalar zoom_score(Scalar expected_gain, Scalar classifier_weight) {
  return expected_gain / classifier_weight;
}

}  // namespace activesense::zoom
