#include "activesense/estimation/consistency.hpp"

#include <limits>

#include <catch2/catch.hpp>

using activesense::core::MatrixStatus;
using activesense::estimation::average_consistency_band;
using activesense::estimation::chi_square_quantile;
using activesense::estimation::normalised_error_squared;

TEST_CASE("chi-square quantiles match the tables", "[estimation][consistency]") {
  CHECK(chi_square_quantile(0.95, 1) == Approx(3.841458820694124).epsilon(1e-12));
  CHECK(chi_square_quantile(0.99, 4) == Approx(13.276704135987622).epsilon(1e-12));
  CHECK(chi_square_quantile(0.975, 9) == Approx(19.02276780988).epsilon(1e-9));
  CHECK(chi_square_quantile(0.025, 10) == Approx(3.246972780236).epsilon(1e-9));
  CHECK_THROWS_AS(chi_square_quantile(1.0, 3), activesense::core::InvalidArgument);
  CHECK_THROWS_AS(chi_square_quantile(0.5, 0), activesense::core::InvalidArgument);
}

TEST_CASE("average NEES band narrows with the number of runs", "[estimation][consistency]") {
  const auto one = average_consistency_band(9, 1);
  const auto fifty = average_consistency_band(9, 50);
  CHECK(one.lower == Approx(2.700389499).epsilon(1e-8));  // chi2(0.025, 9)
  CHECK(one.upper == Approx(19.02276780988).epsilon(1e-9));
  CHECK(fifty.lower > one.lower);
  CHECK(fifty.upper < one.upper);
  CHECK(fifty.contains(9.0));
  CHECK_FALSE(fifty.contains(12.0));
  CHECK_THROWS_AS(average_consistency_band(0, 10), activesense::core::InvalidArgument);
}

TEMPLATE_TEST_CASE("normalised error squared", "[estimation][consistency]", float, double) {
  using S = TestType;
  Eigen::Matrix<S, 3, 3> p = Eigen::Matrix<S, 3, 3>::Zero();
  p.diagonal() << S(4), S(1), S(0.25);
  const Eigen::Matrix<S, 3, 1> e(S(2), S(1), S(0.5));
  const auto nees = normalised_error_squared(e, p);
  REQUIRE(nees.ok());
  CHECK(nees.value == Approx(S(3)));
  CHECK(normalised_error_squared(e, Eigen::Matrix<S, 3, 3>(-p)).status == MatrixStatus::not_positive_definite);
  Eigen::Matrix<S, 3, 1> nan_e = e;
  nan_e(1) = std::numeric_limits<S>::quiet_NaN();
  CHECK_FALSE(normalised_error_squared(nan_e, p).ok());
  const Eigen::Matrix<S, Eigen::Dynamic, 1> wrong_size = Eigen::Matrix<S, Eigen::Dynamic, 1>::Ones(2);
  const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> p_dynamic = p;
  CHECK_FALSE(normalised_error_squared(wrong_size, p_dynamic).ok());
}
