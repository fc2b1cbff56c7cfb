#include "activesense/zoom/visibility.hpp"

#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"
#include "support/zoom_scene.hpp"

using activesense::zoom::ObservationPrediction;
using activesense::zoom::paired_visibility;
using activesense::zoom::SensorWindow;
using activesense::zoom::Visibility;
using activesense::zoom::VisibilityEstimator;
using activesense::zoom::VisibilityMethod;

namespace {

struct Case {
  const char* name;
  ObservationPrediction<double> prediction;
  SensorWindow<double> left, right;
};

// The predicted observation of a realistic stereo case: the scene's head fixating `gaze`, the
// target at `target` with isotropic sd sigma_m, both lenses at motor position `zoom`, 0.5 px
// noise, an 8 px template margin.
Case stereo_case(const char* name, const Eigen::Vector3d& target, const Eigen::Vector3d& gaze, double sigma_m,
                 double zoom) {
  const activesense::test::ZoomScene scene;
  const auto k = scene.lens.intrinsics(zoom);
  const auto cameras = scene.head.cameras(scene.head.fixate(gaze).joints, k, k);
  const auto p = activesense::geometry::project(cameras, target);
  REQUIRE(p.ok());
  Case c{name, {}, SensorWindow<double>::of(k, 8.0), SensorWindow<double>::of(k, 8.0)};
  c.prediction.mean = p.pixels;
  c.prediction.covariance = p.jacobian * Eigen::Matrix3d::Identity() * sigma_m * sigma_m * p.jacobian.transpose() +
                            Eigen::Matrix4d::Identity() * 0.25;
  return c;
}

// Reference: 4,000,000 samples of the 4-D normal, streamed (sd of a probability <= 2.5e-4).
Visibility<double> reference(const Case& c) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  const Eigen::Matrix4d l = Eigen::LLT<Eigen::Matrix4d>(c.prediction.covariance).matrixL();
  const int n = 4000000;
  int both = 0, left = 0, right = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d o = c.prediction.mean + l * Eigen::Vector4d(normal(rng), normal(rng), normal(rng), normal(rng));
    const bool a = c.left.contains(o(0), o(1)), b = c.right.contains(o(2), o(3));
    both += a && b;
    left += a;
    right += b;
  }
  Visibility<double> v;
  v.both = double(both) / n;
  v.left_only = double(left - both) / n;
  v.right_only = double(right - both) / n;
  v.none = 1.0 - v.both - v.left_only - v.right_only;
  return v;
}

// The biased shortcut nobody should reintroduce: four independent interval probabilities.
double independent_product(const Case& c) {
  const auto& m = c.prediction.mean;
  const auto& s = c.prediction.covariance;
  const auto interval = [&](int i, double lo, double hi) {
    const double sd = std::sqrt(s(i, i));
    return activesense::zoom::normal_cdf((hi - m(i)) / sd) - activesense::zoom::normal_cdf((lo - m(i)) / sd);
  };
  return interval(0, c.left.u_min, c.left.u_max) * interval(1, c.left.v_min, c.left.v_max) *
         interval(2, c.right.u_min, c.right.u_max) * interval(3, c.right.v_min, c.right.v_max);
}

}  // namespace

TEST_CASE("visibility: paired agrees with a 4-D reference in realistic stereo cases", "[zoom][visibility][slow]") {
  const Eigen::Vector3d target(3.0, 0.1, -0.3);
  const std::vector<Case> cases{
      // fixated, wide zoom, certain: visible
      stereo_case("fixated, wide, sd 2 cm", target, target, 0.02, 0.0),
      // fixated, long zoom (fx 5000), uncertain: the field of view is +-0.19 m at 3 m
      stereo_case("fixated, 10x, sd 15 cm", target, target, 0.15, 1000.0),
      // gaze 26 cm above the target at 5x (fx 2506 px): the target near the lower image edge
      stereo_case("target near the lower edge, 5x, sd 5 cm", target, target + Eigen::Vector3d(0, 0, 0.26), 0.05, 700.0),
      // gaze 36 cm to the side at 5x: the target near the side edges, nearer in one camera
      stereo_case("target near a side edge, 5x, sd 5 cm", target, target + Eigen::Vector3d(0, 0.36, 0.0), 0.05, 700.0),
      // close target at 2 m, 3x, strong vergence
      stereo_case("2 m, 3x, sd 8 cm", Eigen::Vector3d(2.0, -0.2, -0.5), Eigen::Vector3d(2.0, -0.2, -0.5), 0.08, 480.0),
  };
  bool product_biased_somewhere = false;
  for (const auto& c : cases) {
    INFO(c.name);
    const auto fast = paired_visibility(c.prediction, c.left, c.right);
    const auto ref = reference(c);
    REQUIRE(fast.ok());
    CHECK(fast.method == VisibilityMethod::paired);
    INFO("paired both " << fast.both << " left only " << fast.left_only << " right only " << fast.right_only
                        << " none " << fast.none << "; reference " << ref.both << " " << ref.left_only << " "
                        << ref.right_only << " " << ref.none << "; coupling " << fast.cross_coupling
                        << "; independent product " << independent_product(c));
    CHECK(fast.cross_coupling < 0.05);
    CHECK(std::abs(fast.both - ref.both) < 1e-3);
    CHECK(std::abs(fast.left_only - ref.left_only) < 1e-3);
    CHECK(std::abs(fast.right_only - ref.right_only) < 1e-3);
    CHECK(std::abs(fast.none - ref.none) < 1e-3);
    CHECK(fast.both + fast.left_only + fast.right_only + fast.none == Approx(1.0));
    if (std::abs(independent_product(c) - ref.both) > 0.02) product_biased_somewhere = true;
  }
  CHECK(product_biased_somewhere);
}

TEST_CASE("visibility: the product of four independent terms is biased at the image edge", "[zoom][visibility]") {
  const Eigen::Vector3d target(3.0, 0.1, -0.3);
  const auto c = stereo_case("edge", target, target + Eigen::Vector3d(0, 0, 0.26), 0.05, 700.0);
  const auto ref = reference(c);
  INFO("reference " << ref.both << ", paired " << paired_visibility(c.prediction, c.left, c.right).both
                    << ", independent product " << independent_product(c));
  CHECK(ref.both > 0.1);
  CHECK(ref.both < 0.9);
  CHECK(std::abs(independent_product(c) - ref.both) > 0.05);
}

TEST_CASE("visibility: strong u-v coupling falls back to Monte Carlo", "[zoom][visibility]") {
  std::mt19937_64 rng(4);
  const VisibilityEstimator<double> estimator(200000, rng, 0.05);
  Case c{"coupled", {}, {0.0, 100.0, 0.0, 100.0}, {0.0, 100.0, 0.0, 100.0}};
  c.prediction.mean << 90.0, 90.0, 90.0, 90.0;
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity() * 100.0;
  s(0, 1) = s(1, 0) = 60.0;  // corr(uL, vL) = 0.6: the paired method's assumption fails
  s(2, 3) = s(3, 2) = 60.0;
  c.prediction.covariance = s;
  const auto paired = paired_visibility(c.prediction, c.left, c.right);
  const auto v = estimator.estimate(c.prediction, c.left, c.right);
  const auto ref = reference(c);
  CHECK(paired.cross_coupling == Approx(0.6));
  CHECK(v.method == VisibilityMethod::monte_carlo);
  INFO("paired " << paired.both << ", Monte Carlo " << v.both << ", reference " << ref.both);
  CHECK(std::abs(v.both - ref.both) < 5e-3);                 // 200,000 samples: sd 1.1e-3
  CHECK(std::abs(paired.both - ref.both) > 5e-3);            // the assumption's error
}

TEST_CASE("visibility: Monte Carlo's written-out triangular product counts as Eigen's product does", "[zoom][visibility]") {
  // The estimator's samples drawn again from the same seed, in the constructor's order, and
  // counted through Eigen's product: every count equal, for windows that cut the belief.
  const int n = 5000;
  std::mt19937_64 rng(11), again(11);
  const VisibilityEstimator<double> estimator(n, rng);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 7, Eigen::Dynamic> z(7, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < 7; ++i) z(i, j) = normal(again);
  std::mt19937_64 draw(12);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int cutting = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix4d a = Eigen::Matrix4d::NullaryExpr([&] { return uniform(draw); });
    ObservationPrediction<double> p;
    p.covariance = a * a.transpose() * 400.0 + Eigen::Matrix4d::Identity();
    p.mean = Eigen::Vector4d::NullaryExpr([&] { return 50.0 + 40.0 * uniform(draw); });
    const SensorWindow<double> window{0.0, 60.0, 10.0, 70.0};
    const Eigen::Matrix4d l = Eigen::LLT<Eigen::Matrix4d>(p.covariance).matrixL();
    int both = 0, left = 0, right = 0;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector4d o = p.mean + l * z.col(j).tail<4>();
      const bool in_l = window.contains(o(0), o(1)), in_r = window.contains(o(2), o(3));
      both += in_l && in_r;
      left += in_l;
      right += in_r;
    }
    const auto v = estimator.monte_carlo(p, window, window);
    INFO("trial " << trial << ": " << both << " in both, " << left << " left, " << right << " right");
    REQUIRE(v.ok());
    CHECK(v.both == double(both) / n);
    CHECK(v.left() == Approx(double(left) / n).epsilon(0).margin(1e-15));
    CHECK(v.right() == Approx(double(right) / n).epsilon(0).margin(1e-15));
    cutting += both > 0 && both < n;
  }
  CHECK(cutting >= 15);  // the windows cut the belief: the counts are not all or nothing
}

TEST_CASE("visibility: common random numbers, nonlinear Monte Carlo, bad input", "[zoom][visibility]") {
  const Eigen::Vector3d target(3.0, 0.1, -0.3);
  const auto c = stereo_case("fixated, 10x", target, target, 0.15, 1000.0);
  std::mt19937_64 rng(5);
  const VisibilityEstimator<double> estimator(20000, rng);
  const auto a = estimator.monte_carlo(c.prediction, c.left, c.right);
  CHECK(estimator.monte_carlo(c.prediction, c.left, c.right).both == a.both);
  // Common random numbers make candidates compare without jitter: a mean moved by 1e-3 px changes
  // the estimate only by the samples that cross a window edge (0.04 expected: the u density at
  // the edges is 1e-3 per px), where fresh samples would scatter it by sqrt(2 p (1 - p) / n) = 5e-3.
  ObservationPrediction<double> nudged = c.prediction;
  nudged.mean(0) += 1e-3;
  CHECK(std::abs(estimator.monte_carlo(nudged, c.left, c.right).both - a.both) <= 2.0 / estimator.samples());
  const auto paired = paired_visibility(c.prediction, c.left, c.right);
  CHECK(std::abs(a.both - paired.both) < 0.015);  // sd 3.5e-3 at 20,000 samples

  // Nonlinear: the same belief through the real projection.
  const activesense::test::ZoomScene scene;
  const auto k = scene.lens.intrinsics(1000.0);
  const auto cameras = scene.head.cameras(scene.head.fixate(target).joints, k, k);
  const auto nonlinear = estimator.monte_carlo_nonlinear(target, Eigen::Matrix3d::Identity() * 0.0225, cameras, 0.5, 0.5,
                                                         c.left, c.right);
  REQUIRE(nonlinear.ok());
  CHECK(std::abs(nonlinear.both - paired.both) < 0.03);

  ObservationPrediction<double> bad = c.prediction;
  bad.covariance(0, 0) = -1.0;
  CHECK_FALSE(paired_visibility(bad, c.left, c.right).ok());
  CHECK_FALSE(estimator.monte_carlo(bad, c.left, c.right).ok());
  bad = c.prediction;
  bad.mean(2) = std::nan("");
  CHECK_FALSE(estimator.estimate(bad, c.left, c.right).ok());
  CHECK_FALSE(estimator.monte_carlo_nonlinear(target, -Eigen::Matrix3d::Identity(), cameras, 0.5, 0.5, c.left, c.right).ok());
  CHECK_THROWS_AS(VisibilityEstimator<double>(0, rng), activesense::core::InvalidArgument);
}
