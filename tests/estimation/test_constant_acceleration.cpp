#include "activesense/estimation/constant_acceleration.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

using activesense::estimation::apply_ego_motion;
using activesense::estimation::ConstantAccelerationModel;
using activesense::estimation::PredictStatus;
using activesense::estimation::TargetFilter;

TEST_CASE("white jerk: F and Q follow the exact discretisation", "[estimation][constant_acceleration]") {
  const ConstantAccelerationModel<double> model{0.7};
  const double dt = 0.04;
  const auto f = ConstantAccelerationModel<double>::transition(dt);
  const auto q = model.process_noise(dt);
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(f(axis, 3 + axis) == dt);
    CHECK(f(axis, 6 + axis) == Approx(dt * dt / 2));
    CHECK(f(3 + axis, 6 + axis) == dt);
    CHECK(q(axis, axis) == Approx(0.7 * std::pow(dt, 5) / 20));
    CHECK(q(axis, 3 + axis) == Approx(0.7 * std::pow(dt, 4) / 8));
    CHECK(q(axis, 6 + axis) == Approx(0.7 * std::pow(dt, 3) / 6));
    CHECK(q(3 + axis, 3 + axis) == Approx(0.7 * std::pow(dt, 3) / 3));
    CHECK(q(3 + axis, 6 + axis) == Approx(0.7 * dt * dt / 2));
    CHECK(q(6 + axis, 6 + axis) == Approx(0.7 * dt));
  }
  // No coupling between axes.
  CHECK(f(0, 4) == 0.0);
  CHECK(q(0, 1) == 0.0);
  CHECK(q(3, 7) == 0.0);

  // Q is the integral of F(s) G q G^T F(s)^T over [0, dt], G = d/d(jerk): Gauss-Legendre with
  // three nodes is exact for the degree-4 integrand.
  Eigen::Matrix<double, 9, 9> integral = Eigen::Matrix<double, 9, 9>::Zero();
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  Eigen::Matrix<double, 9, 3> g = Eigen::Matrix<double, 9, 3>::Zero();
  g.bottomRows<3>().setIdentity();
  for (int i = 0; i < 3; ++i) {
    const double s = dt / 2 * (nodes[i] + 1.0);
    const auto fs = ConstantAccelerationModel<double>::transition(s);
    integral += weights[i] * dt / 2 * (fs * g * 0.7 * g.transpose() * fs.transpose());
  }
  CHECK((integral - q).cwiseAbs().maxCoeff() < 1e-18);
}

TEST_CASE("white jerk: two steps compose into one", "[estimation][constant_acceleration]") {
  // F(a + b) = F(b) F(a) and Q(a + b) = F(b) Q(a) F(b)^T + Q(b), exactly.
  const ConstantAccelerationModel<double> model{0.3};
  const double a = 0.013, b = 0.029;
  const auto fa = ConstantAccelerationModel<double>::transition(a);
  const auto fb = ConstantAccelerationModel<double>::transition(b);
  CHECK((ConstantAccelerationModel<double>::transition(a + b) - fb * fa).cwiseAbs().maxCoeff() < 1e-15);
  const Eigen::Matrix<double, 9, 9> composed = fb * model.process_noise(a) * fb.transpose() + model.process_noise(b);
  CHECK((model.process_noise(a + b) - composed).cwiseAbs().maxCoeff() < 1e-15);
}

TEMPLATE_TEST_CASE("white jerk: dt <= 0 and NaN are rejected, the state untouched", "[estimation][constant_acceleration]",
                   float, double) {
  using S = TestType;
  const ConstantAccelerationModel<S> model;
  TargetFilter<S> filter(Eigen::Matrix<S, 9, 1>::Constant(S(0.5)), Eigen::Matrix<S, 9, 9>::Identity());
  const auto x = filter.state();
  const auto p = filter.covariance();
  CHECK(model.predict(filter, S(0)) == PredictStatus::invalid_input);
  CHECK(model.predict(filter, S(-0.04)) == PredictStatus::invalid_input);
  CHECK(model.predict(filter, std::numeric_limits<S>::quiet_NaN()) == PredictStatus::invalid_input);
  CHECK(model.predict(filter, std::numeric_limits<S>::infinity()) == PredictStatus::invalid_input);
  CHECK(filter.state() == x);
  CHECK(filter.covariance() == p);
  REQUIRE(model.predict(filter, S(0.1)) == PredictStatus::ok);
  CHECK(filter.state()(0) == Approx(S(0.5) + S(0.1) * S(0.5) + S(0.005) * S(0.5)));
  CHECK_THROWS_AS((ConstantAccelerationModel<S>{S(-1)}.validate()), activesense::core::InvalidArgument);
}

TEMPLATE_TEST_CASE("ego-motion re-expresses position, velocity, acceleration and covariance",
                   "[estimation][constant_acceleration]", float, double) {
  using S = TestType;
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  Eigen::Matrix<S, 9, 1> x;
  x << S(2), S(0.5), S(-0.3), S(0.1), S(0), S(0), S(0), S(0.02), S(0);
  Eigen::Matrix<S, 9, 9> p = Eigen::Matrix<S, 9, 9>::Identity() * S(0.01);
  p(0, 0) = S(0.04);
  TargetFilter<S> filter(x, p);
  // The head turned 30 degrees to the left and moved 0.2 m forward: a point ahead-left now lies
  // closer and more to the right.
  const Eigen::Matrix<S, 3, 3> r = Eigen::AngleAxis<S>(activesense::core::deg_to_rad(S(-30)), Vec3::UnitZ()).toRotationMatrix();
  const Vec3 t(S(-0.2), 0, 0);
  REQUIRE(apply_ego_motion(filter, r, t));
  CHECK((filter.state().template head<3>() - (r * x.template head<3>() + t)).norm() < S(1e-5));
  CHECK((filter.state().template segment<3>(3) - r * x.template segment<3>(3)).norm() < S(1e-6));
  CHECK((filter.state().template tail<3>() - r * x.template tail<3>()).norm() < S(1e-6));
  const Eigen::Matrix<S, 3, 3> p_position = r * p.template topLeftCorner<3, 3>() * r.transpose();
  CHECK((filter.covariance().template topLeftCorner<3, 3>() - p_position).cwiseAbs().maxCoeff() < S(1e-6));
  // Determinants (the entropy) do not change under a rigid motion.
  CHECK(filter.covariance().determinant() == Approx(p.determinant()).epsilon(1e-3));
  Eigen::Matrix<S, 3, 3> bad = r;
  bad(0, 0) = std::numeric_limits<S>::quiet_NaN();
  CHECK_FALSE(apply_ego_motion(filter, bad, t));
}

TEST_CASE("white jerk: the structured prediction equals the dense one", "[estimation][constant_acceleration]") {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 9, 9> a;
  for (int i = 0; i < 81; ++i) a(i) = normal(rng);
  const Eigen::Matrix<double, 9, 9> p = a * a.transpose() + Eigen::Matrix<double, 9, 9>::Identity();
  Eigen::Matrix<double, 9, 1> x;
  for (int i = 0; i < 9; ++i) x(i) = normal(rng);
  const double dt = 0.037;
  const ConstantAccelerationModel<double> model{0.2};
  const auto f = ConstantAccelerationModel<double>::transition(dt);
  CHECK((ConstantAccelerationModel<double>::propagate_covariance(p, dt) - f * p * f.transpose()).cwiseAbs().maxCoeff() <
        1e-13);
  TargetFilter<double> structured(x, p), dense(x, p);
  REQUIRE(model.predict(structured, dt) == PredictStatus::ok);
  REQUIRE(dense.predict(f, model.process_noise(dt)) == PredictStatus::ok);
  CHECK((structured.state() - dense.state()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK((structured.covariance() - dense.covariance()).cwiseAbs().maxCoeff() < 1e-13);
}
