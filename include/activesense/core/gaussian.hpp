#pragma once
/// \file
/// Gaussian helpers: the log-determinant of a symmetric positive definite matrix by Cholesky,
/// and the differential entropy of an n-dimensional normal, eq. (2) of the paper:
/// H = n/2 + 1/2 log((2 pi)^n |P|).
///
/// Both report failure as a status instead of returning garbage: a covariance that is empty,
/// not square, non-finite, not symmetric or not positive definite yields no number.

#include <cmath>
#include <limits>
#include <string_view>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "activesense/core/angles.hpp"

namespace activesense::core {

/// Why a matrix was not accepted as a covariance.
enum class MatrixStatus {
  ok,
  empty,
  not_square,
  not_finite,
  not_symmetric,
  not_positive_definite,
};

/// A human-readable name of the status, for logs and error messages.
constexpr std::string_view to_string(MatrixStatus status) {
  switch (status) {
    case MatrixStatus::ok: return "ok";
    case MatrixStatus::empty: return "empty";
    case MatrixStatus::not_square: return "not square";
    case MatrixStatus::not_finite: return "not finite";
    case MatrixStatus::not_symmetric: return "not symmetric";
    case MatrixStatus::not_positive_definite: return "not positive definite";
  }
  return "unknown";
}

/// A scalar that exists only when `status` is ok; otherwise `value` is NaN.
template <typename Scalar>
struct ScalarResult {
  Scalar value = std::numeric_limits<Scalar>::quiet_NaN();
  MatrixStatus status = MatrixStatus::empty;

  constexpr bool ok() const { return status == MatrixStatus::ok; }
};

/// Checks that `a` can be a covariance: non-empty, square, finite, symmetric to a relative
/// tolerance `symmetry_tol` of its largest coefficient. Positive definiteness is left to the
/// Cholesky factorisation that follows.
template <typename Derived>
MatrixStatus check_covariance_shape(const Eigen::MatrixBase<Derived>& a,
                                    typename Derived::RealScalar symmetry_tol =
                                        typename Derived::RealScalar(1e3) *
                                        std::numeric_limits<typename Derived::RealScalar>::epsilon()) {
  if (a.size() == 0) return MatrixStatus::empty;
  if (a.rows() != a.cols()) return MatrixStatus::not_square;
  if (!a.allFinite()) return MatrixStatus::not_finite;
  const auto scale = a.cwiseAbs().maxCoeff();
  if ((a - a.transpose()).cwiseAbs().maxCoeff() > symmetry_tol * scale) {
    return MatrixStatus::not_symmetric;
  }
  return MatrixStatus::ok;
}

/// log |A| of a symmetric positive definite matrix, from the Cholesky factor: 2 sum log L_ii.
/// Never forms the determinant itself, so it neither underflows nor overflows for the
/// covariances of SI-unit states (whose determinants are tiny).
template <typename Derived>
ScalarResult<typename Derived::RealScalar> log_det_spd(const Eigen::MatrixBase<Derived>& a) {
  using Scalar = typename Derived::RealScalar;
  ScalarResult<Scalar> result;
  result.status = check_covariance_shape(a);
  if (!result.ok()) return result;
  using Matrix = Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime,
                               Eigen::ColMajor, Derived::MaxRowsAtCompileTime,
                               Derived::MaxColsAtCompileTime>;
  const Eigen::LLT<Matrix> llt(a);
  const auto diagonal = llt.matrixLLT().diagonal();
  if (llt.info() != Eigen::Success || !(diagonal.array() > Scalar(0)).all()) {
    result.status = MatrixStatus::not_positive_definite;
    return result;
  }
  result.value = Scalar(2) * diagonal.array().log().sum();
  if (!std::isfinite(result.value)) {
    result.status = MatrixStatus::not_positive_definite;
    result.value = std::numeric_limits<Scalar>::quiet_NaN();
  }
  return result;
}

/// Eq. (2): the differential entropy (in nats) of an n-dimensional normal whose covariance has
/// log-determinant `log_det`: n/2 (1 + log 2 pi) + log_det / 2.
template <typename Scalar>
Scalar gaussian_entropy_from_log_det(int n, Scalar log_det) {
  return Scalar(n) * Scalar(0.5) * (Scalar(1) + std::log(two_pi<Scalar>)) +
         Scalar(0.5) * log_det;
}

/// Eq. (2): the differential entropy (in nats) of N(mu, P), or the reason P is not a
/// covariance.
template <typename Derived>
ScalarResult<typename Derived::RealScalar> gaussian_entropy(
    const Eigen::MatrixBase<Derived>& covariance) {
  auto result = log_det_spd(covariance);
  if (result.ok()) {
    result.value = gaussian_entropy_from_log_det(int(covariance.rows()), result.value);
  }
  return result;
}

}  // namespace activesense::core
