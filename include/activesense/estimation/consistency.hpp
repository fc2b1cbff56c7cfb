#pragma once
/// \file
/// Filter consistency statistics (Bar-Shalom, Li and Kirubarajan, 2001, ch. 5): the normalised
/// estimation error squared NEES = e^T P^-1 e, the normalised innovation squared NIS, and
/// chi-square quantiles for gates and for the acceptance bands of averaged NEES/NIS.

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <boost/math/distributions/chi_squared.hpp>

#include "activesense/core/check.hpp"
#include "activesense/core/gaussian.hpp"

namespace activesense::estimation {

/// e^T P^-1 e by Cholesky, or the reason P is not a covariance (status not ok, value NaN).
template <typename DerivedE, typename DerivedP>
core::ScalarResult<typename DerivedP::RealScalar> normalised_error_squared(const Eigen::MatrixBase<DerivedE>& error,
                                                                           const Eigen::MatrixBase<DerivedP>& covariance) {
  using Scalar = typename DerivedP::RealScalar;
  core::ScalarResult<Scalar> result;
  result.status = core::check_covariance_shape(covariance);
  if (!result.ok()) return result;
  if (error.size() != covariance.rows() || !error.allFinite()) {
    result.status = core::MatrixStatus::not_finite;
    return result;
  }
  using Matrix = Eigen::Matrix<Scalar, DerivedP::RowsAtCompileTime, DerivedP::ColsAtCompileTime>;
  const Eigen::LLT<Matrix> llt(covariance);
  if (llt.info() != Eigen::Success) {
    result.status = core::MatrixStatus::not_positive_definite;
    return result;
  }
  const auto e = error.template cast<Scalar>().eval();
  result.value = e.dot(llt.solve(e));
  return result;
}

/// The chi-square quantile: the x with P(X <= x) = probability for X ~ chi2(dof). Throws
/// core::InvalidArgument for dof < 1 or a probability outside (0, 1).
inline double chi_square_quantile(double probability, double dof) {
  core::require(dof >= 1.0 && std::isfinite(dof), "dof", dof, "must be at least 1");
  core::require(probability > 0.0 && probability < 1.0, "probability", probability, "must lie in (0, 1)");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);
}

/// An acceptance band [lower, upper] for an averaged NEES or NIS.
struct ConsistencyBand {
  double lower;
  double upper;

  bool contains(double average) const { return average >= lower && average <= upper; }
};

/// The two-sided acceptance band of the average of `runs` independent NEES (or NIS) values of
/// dimension `dim`: runs * average ~ chi2(runs * dim), so the band is
/// [q((1-c)/2), q((1+c)/2)] / runs for confidence c.
inline ConsistencyBand average_consistency_band(int dim, int runs, double confidence = 0.95) {
  core::require(dim >= 1, "dim", dim, "must be at least 1");
  core::require(runs >= 1, "runs", runs, "must be at least 1");
  core::require(confidence > 0.0 && confidence < 1.0, "confidence", confidence, "must lie in (0, 1)");
  const double dof = double(dim) * double(runs);
  return {chi_square_quantile((1.0 - confidence) / 2.0, dof) / runs,
          chi_square_quantile((1.0 + confidence) / 2.0, dof) / runs};
}

}  // namespace activesense::estimation
