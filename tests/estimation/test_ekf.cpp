#include "activesense/estimation/ekf.hpp"

#include <limits>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

using activesense::core::InvalidArgument;
using activesense::estimation::ExtendedKalmanFilter;
using activesense::estimation::PredictStatus;
using activesense::estimation::UpdateStatus;

namespace {

// A 2-D constant-velocity model with position measurements: a linear system on which the EKF
// must equal the textbook Kalman filter.
using Filter = ExtendedKalmanFilter<double, 4>;
using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

Mat4 transition(double dt) {
  Mat4 f = Mat4::Identity();
  f(0, 2) = f(1, 3) = dt;
  return f;
}

Mat4 process_noise(double dt, double q) {
  Mat4 m = Mat4::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    m(axis, axis) = q * dt * dt * dt / 3.0;
    m(axis, axis + 2) = m(axis + 2, axis) = q * dt * dt / 2.0;
    m(axis + 2, axis + 2) = q * dt;
  }
  return m;
}

Eigen::Matrix<double, 2, 4> observation() {
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  return h;
}

Filter make_filter() {
  Mat4 p0 = Mat4::Identity();
  p0.diagonal() << 1.0, 2.0, 0.5, 0.5;
  return Filter(Vec4(0.1, -0.2, 0.3, 0.0), p0);
}

}  // namespace

TEST_CASE("ekf: on a linear model it equals the textbook Kalman filter", "[estimation][ekf]") {
  Filter filter = make_filter();
  Vec4 x = filter.state();
  Mat4 p = filter.covariance();
  const auto h = observation();
  Eigen::Matrix2d r;
  r << 0.04, 0.01, 0.01, 0.09;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int step = 0; step < 200; ++step) {
    const double dt = 0.02 + 0.01 * (step % 3);
    const Mat4 f = transition(dt), q = process_noise(dt, 0.5);
    REQUIRE(filter.predict(f, q) == PredictStatus::ok);
    x = f * x;
    p = f * p * f.transpose() + q;
    const Eigen::Vector2d z(0.1 * step * dt + noise(rng), -0.2 + noise(rng));
    const auto result = filter.update(z, Eigen::Vector2d(h * filter.state()), h, r);
    REQUIRE(result.accepted());
    // Textbook form: explicit inverse, K = P H^T S^-1, P = (I - K H) P.
    const Eigen::Matrix2d s = h * p * h.transpose() + r;
    const Eigen::Matrix<double, 4, 2> k = p * h.transpose() * s.inverse();
    const Eigen::Vector2d y = z - h * x;
    CHECK(result.nis == Approx(y.dot(s.inverse() * y)).epsilon(1e-12));
    x = x + k * y;
    p = (Mat4::Identity() - k * h) * p;
    REQUIRE((filter.state() - x).cwiseAbs().maxCoeff() < 1e-12);
    REQUIRE((filter.covariance() - p).cwiseAbs().maxCoeff() < 1e-12 * p.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("ekf: the hypothetical posterior equals the update's, and changes nothing", "[estimation][ekf]") {
  Filter filter = make_filter();
  const auto h = observation();
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * 0.05;
  const Vec4 x_before = filter.state();
  const Mat4 p_before = filter.covariance();
  const auto hypothetical = filter.hypothetical_posterior(h, r);
  REQUIRE(hypothetical.ok);
  CHECK(filter.state() == x_before);
  CHECK(filter.covariance() == p_before);
  REQUIRE(filter.update(Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d(h * filter.state()), h, r).accepted());
  CHECK((filter.covariance() - hypothetical.covariance).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("ekf: the Mahalanobis gate rejects outliers and leaves the state", "[estimation][ekf]") {
  Filter filter = make_filter();
  const auto h = observation();
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * 0.01;
  const Vec4 x_before = filter.state();
  const Mat4 p_before = filter.covariance();
  const double gate = 13.8155;  // chi2(0.999, 2)
  const auto far = filter.update(Eigen::Vector2d(50.0, 0.0), Eigen::Vector2d(h * filter.state()), h, r, gate);
  CHECK(far.status == UpdateStatus::gated_out);
  CHECK(far.nis > gate);
  CHECK(filter.state() == x_before);
  CHECK(filter.covariance() == p_before);
  const auto near = filter.update(Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(h * filter.state()), h, r, gate);
  CHECK(near.accepted());
}

TEST_CASE("ekf: bad input is a status and leaves the state untouched", "[estimation][ekf]") {
  Filter filter = make_filter();
  const auto h = observation();
  const Vec4 x_before = filter.state();
  const Mat4 p_before = filter.covariance();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d hx = h * filter.state();
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * 0.01;

  CHECK(filter.update(Eigen::Vector2d(nan, 0.0), hx, h, r).status == UpdateStatus::invalid_input);
  Eigen::Matrix2d r_nan = r;
  r_nan(0, 1) = nan;
  CHECK(filter.update(Eigen::Vector2d(0.0, 0.0), hx, h, r_nan).status == UpdateStatus::invalid_input);
  // A singular innovation covariance: no observation of the state and no noise.
  const Eigen::Matrix<double, 2, 4> zero_h = Eigen::Matrix<double, 2, 4>::Zero();
  const auto singular = filter.update(Eigen::Vector2d(0.0, 0.0), hx, zero_h, Eigen::Matrix2d::Zero().eval());
  CHECK(singular.status == UpdateStatus::numerical_failure);
  CHECK(std::isnan(singular.nis));
  // A negative-definite R makes S indefinite.
  CHECK(filter.update(Eigen::Vector2d(0.0, 0.0), hx, h, Eigen::Matrix2d(-10.0 * Eigen::Matrix2d::Identity()))
            .status == UpdateStatus::numerical_failure);
  CHECK_FALSE(filter.hypothetical_posterior(zero_h, Eigen::Matrix2d::Zero().eval()).ok);
  Mat4 f_nan = transition(0.1);
  f_nan(0, 0) = nan;
  CHECK(filter.predict(f_nan, process_noise(0.1, 1.0)) == PredictStatus::invalid_input);
  CHECK_FALSE(filter.transform(f_nan, Vec4::Zero()));
  CHECK(filter.state() == x_before);
  CHECK(filter.covariance() == p_before);
}

TEST_CASE("ekf: construction requires a finite state and an SPD covariance", "[estimation][ekf]") {
  CHECK_THROWS_WITH(Filter(Vec4::Zero(), -Mat4::Identity()), Catch::Contains("P0 must be symmetric positive definite"));
  Mat4 asymmetric = Mat4::Identity();
  asymmetric(0, 1) = 0.5;
  CHECK_THROWS_AS(Filter(Vec4::Zero(), asymmetric), InvalidArgument);
  CHECK_THROWS_AS(Filter(Vec4::Constant(std::numeric_limits<double>::infinity()), Mat4::Identity()), InvalidArgument);
}

TEST_CASE("ekf: float filter runs the same model", "[estimation][ekf]") {
  ExtendedKalmanFilter<float, 4> filter(Eigen::Vector4f::Zero(), Eigen::Matrix4f::Identity());
  Eigen::Matrix<float, 2, 4> h = Eigen::Matrix<float, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0f;
  const auto result = filter.update(Eigen::Vector2f(1.0f, 1.0f), Eigen::Vector2f::Zero().eval(), h,
                                    Eigen::Matrix2f(Eigen::Matrix2f::Identity()));
  REQUIRE(result.accepted());
  CHECK(filter.state()(0) == Approx(0.5f));
  CHECK(filter.covariance()(0, 0) == Approx(0.5f));
  CHECK(result.nis == Approx(1.0f));
}

TEST_CASE("ekf: an update with H's leading columns equals the one with the full H", "[estimation][ekf]") {
  // H = [H_2 0]: a measurement of the position only.
  Filter full = make_filter();
  Filter leading = make_filter();
  Mat4 p = full.covariance();
  p(0, 2) = p(2, 0) = 0.3;
  p(1, 3) = p(3, 1) = -0.2;
  full.reset(full.state(), p);
  leading.reset(leading.state(), p);
  Eigen::Matrix2d h2;
  h2 << 1.0, 0.2, -0.1, 0.9;
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h.leftCols<2>() = h2;
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * 0.02;
  const Eigen::Vector2d z(0.4, -0.1);
  const auto a = full.update(z, Eigen::Vector2d(h * full.state()), h, r);
  const auto b = leading.update(z, Eigen::Vector2d(h * leading.state()), h2, r);
  REQUIRE(a.accepted());
  REQUIRE(b.accepted());
  CHECK(a.nis == Approx(b.nis).epsilon(1e-14));
  CHECK((full.state() - leading.state()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((full.covariance() - leading.covariance()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((full.hypothetical_posterior(h, r).covariance - leading.hypothetical_posterior(h2, r).covariance)
            .cwiseAbs()
            .maxCoeff() < 1e-15);
}

TEST_CASE("ekf: predict_to rejects non-finite moments", "[estimation][ekf]") {
  Filter filter = make_filter();
  const Vec4 x = filter.state();
  Mat4 p = filter.covariance();
  p(2, 2) = std::numeric_limits<double>::infinity();
  CHECK(filter.predict_to(x, p) == PredictStatus::invalid_input);
  CHECK(filter.covariance() == make_filter().covariance());
  CHECK(filter.predict_to(Vec4(1, 2, 3, 4), Mat4::Identity()) == PredictStatus::ok);
  CHECK(filter.state() == Vec4(1, 2, 3, 4));
}
