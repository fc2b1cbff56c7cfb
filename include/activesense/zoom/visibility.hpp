#pragma once
/// \file
/// Visibility weights of eq. (5) of the paper: the probabilities that the target will be
/// observable in both cameras (w1), in the left only, in the right only, or in neither (w2 in
/// the paper's two-case form), for a candidate zoom action, given the predicted observation
/// N(h, S) of (uL, vL, uR, vR), S = H P- H^T + R.
///
/// "Observable" means inside the sensor shrunk by a margin (the tracker template's half size
/// at the candidate zoom). Methods:
/// - paired (fast): (uL, uR) and (vL, vR) as two bivariate normals over rectangles, exact for
///   each pair (bivariate_normal.hpp), assuming u independent of v. The cameras' vertical
///   coordinates are strongly correlated (shared tilt; corr up to 0.9998), so a product of four
///   independent terms would be biased; pairing is accurate to about 1e-4 while the
///   cross-coupling max |corr(u_i, v_j)| is small. Above `coupling_limit` the estimator falls
///   back to Monte Carlo.
/// - Monte Carlo with common random numbers: one fixed set of standard-normal samples, reused
///   for every candidate, so that comparing candidates does not jitter; on the linearised
///   observation, or on the nonlinear projection of position samples.

#include <cmath>
#include <random>
#include <string_view>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/zoom/bivariate_normal.hpp"

namespace activesense::zoom {

/// Where a point must project to be tracked: the sensor shrunk by a margin, pixels (pixel
/// centres at integers, the sensor's edges half a pixel beyond).
template <typename Scalar>
struct SensorWindow {
  Scalar u_min, u_max, v_min, v_max;

  /// The window of a camera with intrinsics k and a margin of margin_px on every side (empty
  /// when the margin exceeds half the image).
  static SensorWindow of(const geometry::PinholeIntrinsics<Scalar>& k, Scalar margin_px) {
    return {margin_px - Scalar(0.5), Scalar(k.width) - Scalar(0.5) - margin_px, margin_px - Scalar(0.5),
            Scalar(k.height) - Scalar(0.5) - margin_px};
  }

  bool contains(Scalar u, Scalar v) const { return u >= u_min && u <= u_max && v >= v_min && v <= v_max; }
};

/// The predicted observation of the target, N(mean, covariance) over (uL, vL, uR, vR).
template <typename Scalar>
struct ObservationPrediction {
  Eigen::Matrix<Scalar, 4, 1> mean;
  Eigen::Matrix<Scalar, 4, 4> covariance;
};

/// How a visibility was computed.
enum class VisibilityMethod { paired, monte_carlo, invalid };

constexpr std::string_view to_string(VisibilityMethod method) {
  switch (method) {
    case VisibilityMethod::paired: return "paired";
    case VisibilityMethod::monte_carlo: return "monte_carlo";
    case VisibilityMethod::invalid: return "invalid";
  }
  return "unknown";
}

/// The four visibility cases; they sum to 1. `method` is invalid (all NaN) for a covariance
/// that is not positive definite or non-finite input.
template <typename Scalar>
struct Visibility {
  Scalar both = std::numeric_limits<Scalar>::quiet_NaN();        ///< w1 of eq. (5)
  Scalar left_only = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar right_only = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar none = std::numeric_limits<Scalar>::quiet_NaN();        ///< w2 of eq. (5) in the four-case form
  Scalar cross_coupling = std::numeric_limits<Scalar>::quiet_NaN();  ///< max |corr(u_i, v_j)|
  VisibilityMethod method = VisibilityMethod::invalid;

  bool ok() const { return method != VisibilityMethod::invalid; }
  Scalar left() const { return both + left_only; }
  Scalar right() const { return both + right_only; }
};

namespace detail {

template <typename Scalar>
bool valid_prediction(const ObservationPrediction<Scalar>& p) {
  if (!p.mean.allFinite() || !p.covariance.allFinite()) return false;
  return Eigen::LLT<Eigen::Matrix<Scalar, 4, 4>>(p.covariance).info() == Eigen::Success &&
         (p.covariance.diagonal().array() > Scalar(0)).all();
}

template <typename Scalar>
Scalar cross_coupling(const Eigen::Matrix<Scalar, 4, 4>& s) {
  // Indices: 0 uL, 1 vL, 2 uR, 3 vR.
  Scalar worst = Scalar(0);
  for (int u : {0, 2}) {
    for (int v : {1, 3}) worst = std::fmax(worst, std::abs(s(u, v)) / std::sqrt(s(u, u) * s(v, v)));
  }
  return worst;
}

template <typename Scalar>
Visibility<Scalar> from_marginals(Scalar both, Scalar left, Scalar right) {
  Visibility<Scalar> v;
  v.both = both;
  v.left_only = std::fmax(Scalar(0), left - both);
  v.right_only = std::fmax(Scalar(0), right - both);
  v.none = std::fmax(Scalar(0), Scalar(1) - v.both - v.left_only - v.right_only);
  return v;
}

}  // namespace detail

namespace detail {

// The paired visibility of a prediction already known to be valid (the planner's hot path).
template <typename Scalar>
Visibility<Scalar> paired_visibility_unchecked(const ObservationPrediction<Scalar>& p, const SensorWindow<Scalar>& left,
                                               const SensorWindow<Scalar>& right) {
  const auto& m = p.mean;
  const auto& s = p.covariance;
  const Eigen::Matrix<Scalar, 4, 1> sd = s.diagonal().cwiseSqrt();
  const auto lo = [&](int i, Scalar bound) { return (bound - m(i)) / sd(i); };
  const Scalar rho_u = s(0, 2) / (sd(0) * sd(2));
  const Scalar rho_v = s(1, 3) / (sd(1) * sd(3));
  const Scalar pu = bivariate_normal_rectangle(lo(0, left.u_min), lo(0, left.u_max), lo(2, right.u_min),
                                               lo(2, right.u_max), rho_u);
  const Scalar pv = bivariate_normal_rectangle(lo(1, left.v_min), lo(1, left.v_max), lo(3, right.v_min),
                                               lo(3, right.v_max), rho_v);
  const auto interval = [](Scalar a, Scalar b) { return std::fmax(Scalar(0), normal_cdf(b) - normal_cdf(a)); };
  const Scalar pl = interval(lo(0, left.u_min), lo(0, left.u_max)) * interval(lo(1, left.v_min), lo(1, left.v_max));
  const Scalar pr =
      interval(lo(2, right.u_min), lo(2, right.u_max)) * interval(lo(3, right.v_min), lo(3, right.v_max));
  Visibility<Scalar> v = from_marginals(pu * pv, pl, pr);
  v.cross_coupling = cross_coupling(s);
  v.method = VisibilityMethod::paired;
  return v;
}

}  // namespace detail

/// The paired-bivariate visibility (assumes u independent of v; reports the coupling). Invalid
/// for a non-finite prediction or a covariance that is not positive definite.
template <typename Scalar>
Visibility<Scalar> paired_visibility(const ObservationPrediction<Scalar>& p, const SensorWindow<Scalar>& left,
                                     const SensorWindow<Scalar>& right) {
  if (!detail::valid_prediction(p)) return {};
  return detail::paired_visibility_unchecked(p, left, right);
}

/// Visibility by Monte Carlo with common random numbers: a fixed set of standard-normal
/// samples drawn once at construction and reused for every candidate. Immutable after
/// construction; safe to share between threads.
template <typename Scalar>
class VisibilityEstimator {
 public:
  /// `samples` standard-normal 7-vectors (3 for position, 4 for pixel noise) from `rng`;
  /// `coupling_limit`: above it, estimate() falls back from paired to Monte Carlo.
  template <typename Rng>
  VisibilityEstimator(int samples, Rng& rng, Scalar coupling_limit = Scalar(0.05))
      : samples_(7, samples), coupling_limit_(coupling_limit) {
    core::require(samples >= 1, "samples", samples, "must be at least 1");
    core::require_in_range("coupling_limit", coupling_limit, Scalar(0), Scalar(1));
    std::normal_distribution<double> normal;
    for (int j = 0; j < samples; ++j)
      for (int i = 0; i < 7; ++i) samples_(i, j) = Scalar(normal(rng));
  }

  int samples() const { return int(samples_.cols()); }
  Scalar coupling_limit() const { return coupling_limit_; }

  /// Paired when the cross-coupling is at most the limit, Monte Carlo otherwise.
  Visibility<Scalar> estimate(const ObservationPrediction<Scalar>& p, const SensorWindow<Scalar>& left,
                              const SensorWindow<Scalar>& right) const {
    Visibility<Scalar> v = paired_visibility(p, left, right);
    if (v.ok() && v.cross_coupling > coupling_limit_) v = monte_carlo(p, left, right);
    return v;
  }

  /// Monte Carlo on the linearised observation: o_j = mean + L z_j, L L^T = S.
  Visibility<Scalar> monte_carlo(const ObservationPrediction<Scalar>& p, const SensorWindow<Scalar>& left,
                                 const SensorWindow<Scalar>& right) const {
    if (!detail::valid_prediction(p)) return {};
    const Eigen::Matrix<Scalar, 4, 4> l = Eigen::LLT<Eigen::Matrix<Scalar, 4, 4>>(p.covariance).matrixL();
    int both = 0, in_left = 0, in_right = 0;
    // o = mean + L z with L lower triangular, written out: the task's planner calls this for
    // every candidate zoom pair above the coupling limit, 4000 samples each. The sums run in
    // Eigen's order (k = 0, 1, ...; the zeros above the diagonal add nothing), so that the
    // result is Eigen's product's bit for bit.
    const Scalar m0 = p.mean(0), m1 = p.mean(1), m2 = p.mean(2), m3 = p.mean(3);
    const Scalar l00 = l(0, 0), l10 = l(1, 0), l11 = l(1, 1), l20 = l(2, 0), l21 = l(2, 1), l22 = l(2, 2);
    const Scalar l30 = l(3, 0), l31 = l(3, 1), l32 = l(3, 2), l33 = l(3, 3);
    const Scalar* z = samples_.data() + 3;  // column-major: sample j's last four at 7 j + 3
    for (Eigen::Index j = 0; j < samples_.cols(); ++j, z += 7) {
      const Scalar o0 = m0 + l00 * z[0];
      const Scalar o1 = m1 + (l10 * z[0] + l11 * z[1]);
      const Scalar o2 = m2 + ((l20 * z[0] + l21 * z[1]) + l22 * z[2]);
      const Scalar o3 = m3 + (((l30 * z[0] + l31 * z[1]) + l32 * z[2]) + l33 * z[3]);
      const bool a = left.contains(o0, o1), b = right.contains(o2, o3);
      both += a && b;
      in_left += a;
      in_right += b;
    }
    return counted(both, in_left, in_right, detail::cross_coupling(p.covariance));
  }

  /// Monte Carlo on the nonlinear projection: positions q_j = q + L_P z_j projected into both
  /// cameras, plus pixel noise of standard deviations sigma_left_px and sigma_right_px. A
  /// sample behind a camera is not visible in it.
  Visibility<Scalar> monte_carlo_nonlinear(const Eigen::Matrix<Scalar, 3, 1>& position,
                                           const Eigen::Matrix<Scalar, 3, 3>& position_covariance,
                                           const geometry::StereoCameras<Scalar>& cameras, Scalar sigma_left_px,
                                           Scalar sigma_right_px, const SensorWindow<Scalar>& left,
                                           const SensorWindow<Scalar>& right) const {
    const Eigen::LLT<Eigen::Matrix<Scalar, 3, 3>> llt(position_covariance);
    if (!position.allFinite() || !position_covariance.allFinite() || llt.info() != Eigen::Success) return {};
    const Eigen::Matrix<Scalar, 3, 3> l = llt.matrixL();
    int both = 0, in_left = 0, in_right = 0;
    for (Eigen::Index j = 0; j < samples_.cols(); ++j) {
      const Eigen::Matrix<Scalar, 3, 1> q = position + l * samples_.col(j).template head<3>();
      const auto pl = geometry::project(cameras.left, q);
      const auto pr = geometry::project(cameras.right, q);
      const bool a = pl.ok() && left.contains(pl.pixel.x() + sigma_left_px * samples_(3, j),
                                              pl.pixel.y() + sigma_left_px * samples_(4, j));
      const bool b = pr.ok() && right.contains(pr.pixel.x() + sigma_right_px * samples_(5, j),
                                               pr.pixel.y() + sigma_right_px * samples_(6, j));
      both += a && b;
      in_left += a;
      in_right += b;
    }
    return counted(both, in_left, in_right, Scalar(0));
  }

 private:
  Visibility<Scalar> counted(int both, int in_left, int in_right, Scalar coupling) const {
    const Scalar n = Scalar(samples_.cols());
    Visibility<Scalar> v = detail::from_marginals(Scalar(both) / n, Scalar(in_left) / n, Scalar(in_right) / n);
    v.cross_coupling = coupling;
    v.method = VisibilityMethod::monte_carlo;
    return v;
  }

  Eigen::Matrix<Scalar, 7, Eigen::Dynamic> samples_;
  Scalar coupling_limit_;
};

}  // namespace activesense::zoom
