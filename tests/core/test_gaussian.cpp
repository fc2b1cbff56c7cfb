#include "activesense/core/gaussian.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

using activesense::core::gaussian_entropy;
using activesense::core::gaussian_entropy_from_log_det;
using activesense::core::log_det_spd;
using activesense::core::MatrixStatus;
using activesense::core::to_string;

namespace {

template <typename S, int N>
Eigen::Matrix<S, N, N> random_spd(std::mt19937_64& rng, S scale) {
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = normal(rng);
  Eigen::Matrix<double, N, N> spd =
      a * a.transpose() + double(N) * Eigen::Matrix<double, N, N>::Identity();
  return (spd * double(scale)).template cast<S>();
}

}  // namespace

TEMPLATE_TEST_CASE("log_det_spd equals log of the determinant", "[core][gaussian]", float,
                   double) {
  using S = TestType;
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix<S, 4, 4> p = random_spd<S, 4>(rng, S(1));
    const auto result = log_det_spd(p);
    REQUIRE(result.ok());
    const double expected = std::log(p.template cast<double>().determinant());
    REQUIRE(double(result.value) == Approx(expected).epsilon(std::is_same_v<S, float> ? 1e-4 : 1e-12));
  }
}

TEMPLATE_TEST_CASE("log_det_spd works where the determinant underflows", "[core][gaussian]",
                   float, double) {
  using S = TestType;
  // A 9-state covariance in SI units: variances of 1e-10 give |P| = 1e-90, below float's range.
  const Eigen::Matrix<S, 9, 9> p = Eigen::Matrix<S, 9, 9>::Identity() * S(1e-10);
  const auto result = log_det_spd(p);
  REQUIRE(result.ok());
  CHECK(double(result.value) == Approx(9.0 * std::log(1e-10)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("log_det_spd works on dynamic-size matrices", "[core][gaussian]", float,
                   double) {
  using S = TestType;
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> p(3, 3);
  p << 4, 2, 0, 2, 5, 1, 0, 1, 3;
  const auto result = log_det_spd(p);
  REQUIRE(result.ok());
  CHECK(result.value == Approx(std::log(S(4 * 14 - 2 * 6))));  // det = 44
}

TEMPLATE_TEST_CASE("log_det_spd reports bad covariances instead of returning garbage",
                   "[core][gaussian]", float, double) {
  using S = TestType;
  using Dyn = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  CHECK(log_det_spd(Dyn(0, 0)).status == MatrixStatus::empty);
  CHECK(log_det_spd(Dyn::Identity(2, 3)).status == MatrixStatus::not_square);

  Eigen::Matrix<S, 2, 2> p = Eigen::Matrix<S, 2, 2>::Identity();
  p(0, 1) = std::numeric_limits<S>::quiet_NaN();
  p(1, 0) = p(0, 1);
  auto result = log_det_spd(p);
  CHECK(result.status == MatrixStatus::not_finite);
  CHECK(std::isnan(result.value));
  CHECK_FALSE(result.ok());

  p << 1, 0.5, 0.2, 1;
  CHECK(log_det_spd(p).status == MatrixStatus::not_symmetric);

  p << 1, 2, 2, 1;  // eigenvalues 3 and -1
  CHECK(log_det_spd(p).status == MatrixStatus::not_positive_definite);
  p << 1, 1, 1, 1;  // singular
  CHECK(log_det_spd(p).status == MatrixStatus::not_positive_definite);
  p = -Eigen::Matrix<S, 2, 2>::Identity();
  CHECK(log_det_spd(p).status == MatrixStatus::not_positive_definite);
  CHECK(to_string(MatrixStatus::not_positive_definite) == "not positive definite");
}

TEMPLATE_TEST_CASE("differential entropy follows eq. (2)", "[core][gaussian]", float, double) {
  using S = TestType;
  // 1-D: H = 1/2 log(2 pi e sigma^2).
  Eigen::Matrix<S, 1, 1> one;
  one << S(0.25);
  const auto h1 = gaussian_entropy(one);
  REQUIRE(h1.ok());
  CHECK(double(h1.value) == Approx(0.5 * std::log(2.0 * M_PI * std::exp(1.0) * 0.25)).epsilon(1e-6));
  // n-D: H = n/2 + 1/2 log((2 pi)^n |P|), the paper's form, written out.
  std::mt19937_64 rng(3);
  const Eigen::Matrix<S, 9, 9> p = random_spd<S, 9>(rng, S(1e-3));
  const auto h = gaussian_entropy(p);
  REQUIRE(h.ok());
  const double det = p.template cast<double>().determinant();
  const double paper = 9.0 / 2.0 + 0.5 * std::log(std::pow(2.0 * M_PI, 9) * det);
  CHECK(double(h.value) == Approx(paper).epsilon(1e-5));
  CHECK(gaussian_entropy_from_log_det(9, S(std::log(det))) == Approx(S(paper)).epsilon(1e-5));
  // Entropy of a bad covariance is a status too.
  CHECK(gaussian_entropy(-p).status == MatrixStatus::not_positive_definite);
}
