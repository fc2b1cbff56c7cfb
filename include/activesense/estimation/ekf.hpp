#pragma once
/// \file
/// A generic extended Kalman filter on fixed-size Eigen types (section 2.1 of the paper; Bar-
/// Shalom and Fortmann, 1988): the belief N(x, P), a predict step with a process model (F, Q),
/// and an update with a measurement of any dimension (z, h(x), H, R).
///
/// Numerics: the covariance update is in Joseph form,
/// P+ = (I - K H) P (I - K H)^T + K R K^T, followed by symmetrisation; the innovation
/// covariance S = H P H^T + R is solved by Cholesky, never inverted. Per-frame outcomes are
/// status values: an update can be accepted, gated out by a Mahalanobis (chi-square) gate,
/// rejected as invalid input (non-finite z, h, H or R), or fail numerically (S not positive
/// definite); only an accepted update changes the state.

#include <cmath>
#include <limits>
#include <string_view>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/core/gaussian.hpp"

namespace activesense::estimation {

/// The outcome of an update.
enum class UpdateStatus {
  accepted,           ///< the state and covariance were updated
  gated_out,          ///< the innovation failed the Mahalanobis gate; state unchanged
  invalid_input,      ///< non-finite z, h(x), H or R; state unchanged
  numerical_failure,  ///< S not positive definite, or a non-finite posterior; state unchanged
};

/// The outcome of a predict step.
enum class PredictStatus {
  ok,
  invalid_input,  ///< non-finite F, Q or predicted state, or dt <= 0; state unchanged
};

constexpr std::string_view to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::accepted: return "accepted";
    case UpdateStatus::gated_out: return "gated out";
    case UpdateStatus::invalid_input: return "invalid input";
    case UpdateStatus::numerical_failure: return "numerical failure";
  }
  return "unknown";
}

/// What an update did: its status and the normalised innovation squared
/// NIS = y^T S^-1 y (NaN when S could not be factorised).
template <typename Scalar>
struct UpdateResult {
  UpdateStatus status = UpdateStatus::invalid_input;
  Scalar nis = std::numeric_limits<Scalar>::quiet_NaN();

  bool accepted() const { return status == UpdateStatus::accepted; }
};

/// The posterior covariance an update with (H, R) would produce, without changing the filter:
/// what the zoom planner evaluates for each candidate action (eq. (4)-(5)).
template <typename Scalar, int N>
struct HypotheticalPosterior {
  Eigen::Matrix<Scalar, N, N> covariance = Eigen::Matrix<Scalar, N, N>::Zero();
  bool ok = false;
};

/// The extended Kalman filter with an N-dimensional state. Not safe for concurrent use; one
/// filter per tracked target.
template <typename Scalar, int N>
class ExtendedKalmanFilter {
 public:
  using State = Eigen::Matrix<Scalar, N, 1>;
  using Covariance = Eigen::Matrix<Scalar, N, N>;

  /// Starts from the belief N(x0, P0). Throws core::InvalidArgument for a non-finite state or a
  /// covariance that is not symmetric positive definite.
  ExtendedKalmanFilter(const State& x0, const Covariance& p0) { reset(x0, p0); }

  /// Replaces the belief (same checks as the constructor).
  void reset(const State& x0, const Covariance& p0) {
    core::require_all_finite("x0", x0);
    const auto status = core::log_det_spd(p0).status;
    core::require(status == core::MatrixStatus::ok, "P0", core::to_string(status),
                  "must be symmetric positive definite");
    x_ = x0;
    p_ = p0;
  }

  const State& state() const { return x_; }
  const Covariance& covariance() const { return p_; }

  /// Linear process model: x <- F x, P <- F P F^T + Q.
  PredictStatus predict(const Covariance& f, const Covariance& q) { return predict(State(f * x_), f, q); }

  /// Nonlinear process model: x <- f(x) given as `predicted_state`, P <- F P F^T + Q with F the
  /// Jacobian of f at the current state.
  PredictStatus predict(const State& predicted_state, const Covariance& f, const Covariance& q) {
    if (!predicted_state.allFinite() || !f.allFinite() || !q.allFinite()) return PredictStatus::invalid_input;
    const Covariance p = symmetrised(f * p_ * f.transpose() + q);
    if (!p.allFinite()) return PredictStatus::invalid_input;
    x_ = predicted_state;
    p_ = p;
    return PredictStatus::ok;
  }

  /// Sets the predicted belief computed by a process model that exploits its own structure
  /// (e.g. ConstantAccelerationModel::predict): x <- x_pred, P <- symmetrised P_pred.
  /// Non-finite input is rejected and leaves the state untouched.
  PredictStatus predict_to(const State& predicted_state, const Covariance& predicted_covariance) {
    if (!predicted_state.allFinite() || !predicted_covariance.allFinite()) return PredictStatus::invalid_input;
    x_ = predicted_state;
    p_ = symmetrised(predicted_covariance);
    return PredictStatus::ok;
  }

  /// Update with measurement z, predicted measurement h(x), Jacobian H and noise R. H may be
  /// given as its K leading columns (M x K, K <= N) when the measurement depends only on the
  /// first K state components, as an image position depends only on the target's position:
  /// H = [H_K 0]. The update then costs O(N^2 K) instead of O(N^3). With `gate_chi2` > 0, an
  /// innovation whose NIS exceeds it is gated out (use a chi-square quantile for M degrees of
  /// freedom, estimation/consistency.hpp).
  template <int M, int K>
  UpdateResult<Scalar> update(const Eigen::Matrix<Scalar, M, 1>& z, const Eigen::Matrix<Scalar, M, 1>& h,
                              const Eigen::Matrix<Scalar, M, K>& jacobian, const Eigen::Matrix<Scalar, M, M>& r,
                              Scalar gate_chi2 = Scalar(0)) {
    static_assert(K >= 1 && K <= N, "the Jacobian has at most N columns");
    UpdateResult<Scalar> result;
    if (!z.allFinite() || !h.allFinite() || !jacobian.allFinite() || !r.allFinite() || std::isnan(gate_chi2)) {
      return result;
    }
    const Eigen::Matrix<Scalar, M, 1> y = z - h;
    const Eigen::Matrix<Scalar, M, N> hp = jacobian * p_.template topRows<K>();
    const Eigen::LLT<Eigen::Matrix<Scalar, M, M>> llt(innovation_covariance(hp, jacobian, r));
    if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().array() > Scalar(0)).all()) {
      result.status = UpdateStatus::numerical_failure;
      return result;
    }
    result.nis = y.dot(llt.solve(y));
    if (gate_chi2 > Scalar(0) && !(result.nis <= gate_chi2)) {
      result.status = UpdateStatus::gated_out;
      return result;
    }
    // K = P H^T S^-1, i.e. K^T = S^-1 (H P).
    const Eigen::Matrix<Scalar, N, M> gain = llt.solve(hp).transpose();
    const State x = x_ + gain * y;
    const Covariance p = joseph_update(gain, jacobian, r);
    if (!x.allFinite() || !p.allFinite()) {
      result.status = UpdateStatus::numerical_failure;
      return result;
    }
    x_ = x;
    p_ = p;
    result.status = UpdateStatus::accepted;
    return result;
  }

  /// The posterior covariance an update with (H, R) would give, leaving the filter as it is.
  /// H may be given as its K leading columns, as for update().
  template <int M, int K>
  HypotheticalPosterior<Scalar, N> hypothetical_posterior(const Eigen::Matrix<Scalar, M, K>& jacobian,
                                                          const Eigen::Matrix<Scalar, M, M>& r) const {
    static_assert(K >= 1 && K <= N, "the Jacobian has at most N columns");
    HypotheticalPosterior<Scalar, N> result;
    if (!jacobian.allFinite() || !r.allFinite()) return result;
    const Eigen::Matrix<Scalar, M, N> hp = jacobian * p_.template topRows<K>();
    const Eigen::LLT<Eigen::Matrix<Scalar, M, M>> llt(innovation_covariance(hp, jacobian, r));
    if (llt.info() != Eigen::Success) return result;
    result.covariance = joseph_update(Eigen::Matrix<Scalar, N, M>(llt.solve(hp).transpose()), jacobian, r);
    result.ok = result.covariance.allFinite();
    return result;
  }

  /// Applies a known linear map to the belief: x <- T x + b, P <- T P T^T (used for ego-motion,
  /// constant_acceleration.hpp). Returns false, leaving the state, for non-finite input.
  bool transform(const Covariance& t, const State& offset) {
    if (!t.allFinite() || !offset.allFinite()) return false;
    const State x = t * x_ + offset;
    const Covariance p = symmetrised(t * p_ * t.transpose());
    if (!x.allFinite() || !p.allFinite()) return false;
    x_ = x;
    p_ = p;
    return true;
  }

 private:
  static Covariance symmetrised(const Covariance& p) { return (p + p.transpose()) * Scalar(0.5); }

  // S = H P H^T + R, symmetrised, from H P (M x N) and the K leading columns of H.
  template <int M, int K>
  static Eigen::Matrix<Scalar, M, M> innovation_covariance(const Eigen::Matrix<Scalar, M, N>& hp,
                                                           const Eigen::Matrix<Scalar, M, K>& jacobian,
                                                           const Eigen::Matrix<Scalar, M, M>& r) {
    const Eigen::Matrix<Scalar, M, M> s = hp.template leftCols<K>() * jacobian.transpose() + r;
    return (s + s.transpose()) * Scalar(0.5);
  }

  // Joseph form (I - G) P (I - G)^T + K R K^T with G = K H = [K H_K 0], symmetrised:
  // A = P - (K H_K) P_top, then A - A_left (K H_K)^T.
  template <int M, int K>
  Covariance joseph_update(const Eigen::Matrix<Scalar, N, M>& gain, const Eigen::Matrix<Scalar, M, K>& jacobian,
                           const Eigen::Matrix<Scalar, M, M>& r) const {
    const Eigen::Matrix<Scalar, N, K> g = gain * jacobian;
    const Covariance a = p_ - g * p_.template topRows<K>();
    return symmetrised(a - a.template leftCols<K>() * g.transpose() + gain * r * gain.transpose());
  }

  State x_;
  Covariance p_;
};

}  // namespace activesense::estimation
