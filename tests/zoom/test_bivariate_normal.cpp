#include "activesense/zoom/bivariate_normal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

#include <catch2/catch.hpp>

using activesense::zoom::bivariate_normal_cdf;
using activesense::zoom::bivariate_normal_rectangle;
using activesense::zoom::normal_cdf;

namespace {

// Reference: Phi2(h, k; rho) = int_{-inf}^{h} phi(x) Phi((k - rho x) / sqrt(1 - rho^2)) dx by
// composite Simpson on [-12, h] with 200,000 intervals (the integrand's finest feature is
// sqrt(1 - rho^2) >= 0.02 wide here, 330 intervals across).
double reference(double h, double k, double rho) {
  const double lo = -12.0;
  if (h <= lo) return 0.0;
  const int n = 200000;
  const double dx = (h - lo) / n, root = std::sqrt(1.0 - rho * rho);
  const auto f = [&](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI) * normal_cdf((k - rho * x) / root); };
  double sum = f(lo) + f(h);
  for (int i = 1; i < n; ++i) sum += f(lo + i * dx) * (i % 2 ? 4.0 : 2.0);
  return sum * dx / 3.0;
}

}  // namespace

TEST_CASE("bivariate normal: closed forms", "[zoom][bivariate_normal]") {
  for (double h : {-2.0, -0.3, 0.0, 0.7, 3.0})
    for (double k : {-1.5, 0.0, 0.4, 2.5}) CHECK(bivariate_normal_cdf(h, k, 0.0) == Approx(normal_cdf(h) * normal_cdf(k)).margin(1e-15));
  for (double rho : {-0.99, -0.5, 0.0, 0.3, 0.9, 0.9998})
    CHECK(bivariate_normal_cdf(0.0, 0.0, rho) == Approx(0.25 + std::asin(rho) / (2.0 * M_PI)).margin(1e-15));
  // Perfect correlation: X = Y, or X = -Y.
  CHECK(bivariate_normal_cdf(0.5, 1.0, 1.0) == Approx(normal_cdf(0.5)));
  CHECK(bivariate_normal_cdf(0.5, 1.0, -1.0) == Approx(normal_cdf(0.5) + normal_cdf(1.0) - 1.0));
  CHECK(bivariate_normal_cdf(-std::numeric_limits<double>::infinity(), 1.0, 0.5) == 0.0);
  CHECK(bivariate_normal_cdf(std::numeric_limits<double>::infinity(), 1.0, 0.5) == Approx(normal_cdf(1.0)));
  CHECK(std::isnan(bivariate_normal_cdf(std::nan(""), 1.0, 0.5)));
}

TEMPLATE_TEST_CASE("bivariate normal: perfect correlation, also where the bounds are equal", "[zoom][bivariate_normal]",
                   float, double) {
  using S = TestType;
  // X = Y (rho = 1) or X = -Y (rho = -1): closed forms, finite at h = k (the quadrature for
  // |rho| < 1 divides by 1 - rho^2).
  const double tolerance = std::is_same_v<S, float> ? 1e-6 : 1e-15;
  for (const S h : {S(-1.2), S(0), S(0.5)}) {
    for (const S k : {h, S(-0.5), S(1)}) {
      INFO("h " << h << ", k " << k);
      CHECK(double(bivariate_normal_cdf(h, k, S(1))) == Approx(std::min(normal_cdf(double(h)), normal_cdf(double(k)))).margin(tolerance));
      CHECK(double(bivariate_normal_cdf(h, k, S(-1))) ==
            Approx(std::max(0.0, normal_cdf(double(h)) + normal_cdf(double(k)) - 1.0)).margin(tolerance));
    }
  }
  CHECK(double(bivariate_normal_rectangle(S(-1), S(0.5), S(-2), S(1), S(-1))) ==
        Approx(bivariate_normal_rectangle(-1.0, 0.5, -2.0, 1.0, -1.0)).margin(tolerance));
  // In float, the largest correlation below 1 (1 - 6e-8) stays on the quadrature, as accurate as
  // in double (it differs from the degenerate min(Phi(h), Phi(k)) by 5e-5 here).
  if (std::is_same_v<S, float>) {
    const S near_one = std::nextafter(S(1), S(0));
    CHECK(double(bivariate_normal_cdf(S(0.3), S(0.3), near_one)) ==
          Approx(bivariate_normal_cdf(0.3, 0.3, double(near_one))).margin(1e-6));
  }
}

TEST_CASE("bivariate normal: matches quadrature at any correlation, up to 0.9998", "[zoom][bivariate_normal]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> bound(-3.5, 3.5);
  for (double rho : {-0.95, -0.4, 0.1, 0.6, 0.925, 0.99, 0.9998}) {
    for (int trial = 0; trial < 6; ++trial) {
      const double h = bound(rng), k = bound(rng);
      const double p = bivariate_normal_cdf(h, k, rho);
      REQUIRE(p == Approx(reference(h, k, rho)).margin(1e-10));
      REQUIRE(p == Approx(bivariate_normal_cdf(k, h, rho)).margin(1e-14));
    }
  }
}

TEST_CASE("bivariate normal: rectangles", "[zoom][bivariate_normal]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(bivariate_normal_rectangle(-inf, inf, -inf, inf, 0.7) == Approx(1.0));
  CHECK(bivariate_normal_rectangle(-1.0, 1.0, -inf, inf, 0.7) == Approx(normal_cdf(1.0) - normal_cdf(-1.0)));
  CHECK(bivariate_normal_rectangle(-1.0, 1.0, -2.0, 0.5, 0.0) ==
        Approx((normal_cdf(1.0) - normal_cdf(-1.0)) * (normal_cdf(0.5) - normal_cdf(-2.0))).margin(1e-15));
  CHECK(bivariate_normal_rectangle(1.0, -1.0, -2.0, 0.5, 0.0) == 0.0);  // empty
  // Highly correlated coordinates: the joint probability is near the smaller marginal, far from
  // their product (the bias of treating them as independent).
  const double joint = bivariate_normal_rectangle(-inf, 0.5, -inf, 0.5, 0.9998);
  CHECK(joint == Approx(normal_cdf(0.5)).margin(0.01));
  CHECK(joint - normal_cdf(0.5) * normal_cdf(0.5) > 0.2);
}
