#pragma once
// Test support: central-difference Jacobians, to check analytic ones against.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace activesense::test {

/// d f / d x by central differences with step h (relative to |x_i|, at least h).
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> numeric_jacobian(const F& f, const Eigen::Matrix<double, N, 1>& x, double h = 1e-6) {
  Eigen::Matrix<double, M, N> j;
  for (int i = 0; i < N; ++i) {
    const double step = h * std::max(1.0, std::abs(x(i)));
    Eigen::Matrix<double, N, 1> plus = x, minus = x;
    plus(i) += step;
    minus(i) -= step;
    j.col(i) = (f(plus) - f(minus)) / (2.0 * step);
  }
  return j;
}

/// The largest entry of |a - b| relative to the largest entry of |b|.
template <typename A, typename B>
double relative_error(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

}  // namespace activesense::test
