#include "activesense/grip/kernel_q.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using activesense::core::deg_to_rad;
using activesense::core::two_pi;
using activesense::grip::EvaluationStatus;
using activesense::grip::KernelParameters;
using activesense::grip::KernelRegression;
using activesense::grip::ThetaSample;

namespace {

std::vector<ThetaSample<double>> random_samples(std::size_t n, std::uint64_t seed, double offset = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, two_pi<double>), value(0.0, 10.0);
  std::vector<ThetaSample<double>> samples;
  for (std::size_t i = 0; i < n; ++i) samples.push_back({int(i % 3), angle(rng) + offset, value(rng)});
  return samples;
}

}  // namespace

TEST_CASE("kernel regression: the truncated sum stays within its bound of the exact one", "[grip][kernel_q]") {
  for (double floor : {1e-3, 1e-6, 1e-9}) {
    KernelParameters<double> kernel;
    kernel.width_rad = deg_to_rad(8.0);
    kernel.weight_floor = floor;
    const KernelRegression<double> q(random_samples(3000, 1), kernel);
    for (int i = 0; i < 720; ++i) {
      const double theta = deg_to_rad(0.5 * i);
      const auto truncated = q.evaluate(1, theta);
      const auto exact = q.evaluate_exact(1, theta);
      REQUIRE(truncated.ok());
      REQUIRE(exact.ok());
      REQUIRE(truncated.neighbours < exact.neighbours);
      REQUIRE(std::abs(truncated.value - exact.value) <= truncated.error_bound + 1e-12);
    }
  }
}

TEST_CASE("kernel regression: the distance is circular, the seam at 0 / 2 pi invisible", "[grip][kernel_q]") {
  KernelParameters<double> kernel;
  kernel.width_rad = deg_to_rad(5.0);
  // Two samples 2 degrees either side of the seam: a query on the seam weighs them equally.
  const KernelRegression<double> q({{0, deg_to_rad(359.0), 2.0}, {0, deg_to_rad(1.0), 4.0}}, kernel);
  CHECK(q.evaluate(0, 0.0).value == Approx(3.0));
  CHECK(q.evaluate(0, two_pi<double>).value == Approx(3.0));
  CHECK(q.evaluate(0, deg_to_rad(359.5)).value == Approx(q.evaluate_exact(0, deg_to_rad(359.5)).value));
  CHECK(q.evaluate(0, deg_to_rad(359.5)).neighbours == 2);
}

TEST_CASE("kernel regression: rotating every pose by a constant rotates the function", "[grip][kernel_q]") {
  KernelParameters<double> kernel;
  kernel.width_rad = deg_to_rad(6.0);
  const double shift = deg_to_rad(123.4);
  const KernelRegression<double> q(random_samples(500, 2), kernel);
  const KernelRegression<double> rotated(random_samples(500, 2, shift), kernel);
  for (int i = 0; i < 360; ++i) {
    const double theta = deg_to_rad(double(i));
    const auto a = q.evaluate(2, theta);
    const auto b = rotated.evaluate(2, theta + shift);
    REQUIRE(a.neighbours == b.neighbours);
    REQUIRE(a.value == Approx(b.value).epsilon(1e-12));
  }
}

TEST_CASE("kernel regression: classes are separate (infinite distance across them)", "[grip][kernel_q]") {
  const KernelRegression<double> q({{0, 1.0, 5.0}, {1, 1.0, 9.0}}, {});
  CHECK(q.evaluate(0, 1.0).value == Approx(5.0));
  CHECK(q.evaluate(1, 1.0).value == Approx(9.0));
  CHECK(q.evaluate(7, 1.0).status == EvaluationStatus::unknown_class);
  CHECK(q.classes() == std::vector<int>{0, 1});
  CHECK(q.size(0) == 1);
  CHECK(q.size(5) == 0);
}

TEST_CASE("kernel regression: no support, NaN, and bad parameters", "[grip][kernel_q]") {
  KernelParameters<double> kernel;
  kernel.width_rad = deg_to_rad(1.0);
  const KernelRegression<double> q({{0, 0.0, 5.0}}, kernel);
  const auto far = q.evaluate(0, deg_to_rad(90.0));
  CHECK(far.status == EvaluationStatus::no_support);
  CHECK(std::isnan(far.value));
  CHECK(q.evaluate(0, std::numeric_limits<double>::quiet_NaN()).status == EvaluationStatus::not_finite);
  KernelParameters<double> bad;
  bad.width_rad = 0.0;
  CHECK_THROWS_AS(KernelRegression<double>({}, bad), activesense::core::InvalidArgument);
  bad = {};
  bad.weight_floor = 1.0;
  CHECK_THROWS_AS(KernelRegression<double>({}, bad), activesense::core::InvalidArgument);
  CHECK_THROWS_AS(KernelRegression<double>({{0, std::numeric_limits<double>::infinity(), 1.0}}, {}),
                  activesense::core::InvalidArgument);
}

TEST_CASE("kernel regression in float", "[grip][kernel_q]") {
  const KernelRegression<float> q({{0, 0.1f, 2.0f}, {0, 0.12f, 4.0f}}, {});
  const auto e = q.evaluate(0, 0.11f);
  REQUIRE(e.ok());
  CHECK(e.value == Approx(3.0f));
}

TEMPLATE_TEST_CASE("kernel regression: values up to the largest Scalar give a finite Q^, rescaled exactly",
                   "[grip][kernel_q]", float, double) {
  using Scalar = TestType;
  KernelParameters<Scalar> kernel;
  kernel.width_rad = deg_to_rad(Scalar(20));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<Scalar> angle(Scalar(0), deg_to_rad(Scalar(60))), value(Scalar(0.5), Scalar(1));
  std::vector<ThetaSample<Scalar>> plain, huge;
  // Values in [2^e / 2, 2^e] with 2^e the largest power of two: their plain sums overflow.
  const int e = std::numeric_limits<Scalar>::max_exponent - 1;
  for (int i = 0; i < 200; ++i) {
    const Scalar theta = angle(rng), v = value(rng);
    plain.push_back({0, theta, v});
    huge.push_back({0, theta, std::ldexp(v, e)});
  }
  const KernelRegression<Scalar> q_plain(plain, kernel), q_huge(huge, kernel);
  for (int i = 0; i < 60; ++i) {
    const Scalar theta = deg_to_rad(Scalar(i));
    const auto a = q_plain.evaluate(0, theta), b = q_huge.evaluate(0, theta);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(std::isfinite(b.value));
    // The rescaling is by a power of two: exact, so the huge values' Q^ is the plain one's scaled.
    CHECK(b.value == std::ldexp(a.value, e));
    CHECK(std::isfinite(q_huge.evaluate_exact(0, theta).value));
    CHECK(std::isfinite(b.error_bound));
  }
  // Both signs at full range: the mean of -max and +max is finite (0 when weighted equally).
  const Scalar max = std::numeric_limits<Scalar>::max();
  const KernelRegression<Scalar> q_both({{0, Scalar(0.1), max}, {0, Scalar(0.1), -max}, {0, Scalar(0.1), max}}, kernel);
  const auto m = q_both.evaluate(0, Scalar(0.1));
  REQUIRE(m.ok());
  CHECK(m.value == Approx(max / Scalar(3)).epsilon(1e-5));
}
