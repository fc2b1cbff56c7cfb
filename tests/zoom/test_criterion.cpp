#include "activesense/zoom/criterion.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "activesense/estimation/ekf.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "support/zoom_scene.hpp"

using activesense::zoom::CaseGains;
using activesense::zoom::ClassifierWeight;
using activesense::zoom::expected_information_gain;
using activesense::zoom::information_gain;
using activesense::zoom::Visibility;
using activesense::zoom::VisibilityCases;

TEST_CASE("criterion: the determinant lemma equals a full 9x9 Joseph update per candidate", "[zoom][criterion]") {
  const activesense::test::ZoomScene scene;
  std::mt19937_64 rng(6);
  std::normal_distribution<double> normal;
  const Eigen::Vector3d target(3.0, 0.1, -0.3);
  const auto joints = scene.head.fixate(target).joints;
  Eigen::Matrix<double, 9, 9> a;
  for (int i = 0; i < 81; ++i) a(i) = normal(rng);
  const Eigen::Matrix<double, 9, 9> p = (a * a.transpose() + Eigen::Matrix<double, 9, 9>::Identity()) * 1e-3;
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  x.head<3>() = target;
  const activesense::estimation::TargetFilter<double> filter(x, p);
  const double prior = activesense::core::log_det_spd(p).value;
  for (double zl : {0.0, 250.0, 600.0, 1000.0}) {
    for (double zr : {0.0, 400.0, 1000.0}) {
      const double sl = 0.3 + zl / 2000.0, sr = 0.3 + zr / 2000.0;
      const auto cameras = scene.head.cameras(joints, scene.lens.intrinsics(zl), scene.lens.intrinsics(zr));
      const auto m = activesense::estimation::stereo_measurement(cameras, x);
      const Eigen::Matrix4d r = activesense::estimation::stereo_noise(sl, sr);
      const auto posterior = filter.hypothetical_posterior(m.jacobian, r);
      REQUIRE(posterior.ok);
      const Eigen::Matrix4d s = m.jacobian * p * m.jacobian.transpose() + r;
      const auto gain = information_gain(s, r);
      REQUIRE(gain.ok());
      const double lemma = prior - gain.value;
      const double joseph = activesense::core::log_det_spd(posterior.covariance).value;
      REQUIRE(lemma == Approx(joseph).epsilon(1e-9));
      CHECK(gain.value > 0.0);
    }
  }
}

TEST_CASE("criterion: the gain is the same in metres and in millimetres", "[zoom][criterion]") {
  const activesense::test::ZoomScene metres(1.0), millimetres(1000.0);
  const auto in_m = metres.input(Eigen::Vector3d(3.0, 0.1, -0.3), 0.05);
  const auto in_mm = millimetres.input(Eigen::Vector3d(3.0, 0.1, -0.3), 0.05);
  const auto pm = metres.planner(), pmm = millimetres.planner();
  for (double z : {0.0, 300.0, 800.0}) {
    const auto a = pm.evaluate(in_m, z, z), b = pmm.evaluate(in_mm, z, z);
    REQUIRE(a.gains.both == Approx(b.gains.both).epsilon(1e-9));
    REQUIRE(a.visibility.both == Approx(b.visibility.both).margin(1e-12));
    REQUIRE(a.score == Approx(b.score).epsilon(1e-9));
  }
}

TEST_CASE("criterion: expected gain over two or four cases", "[zoom][criterion]") {
  Visibility<double> v;
  v.both = 0.5;
  v.left_only = 0.2;
  v.right_only = 0.1;
  v.none = 0.2;
  const CaseGains<double> g{10.0, 4.0, 3.0};
  CHECK(expected_information_gain(v, g, VisibilityCases::paper) == Approx(5.0));
  CHECK(expected_information_gain(v, g, VisibilityCases::four) == Approx(5.0 + 0.8 + 0.3));
  CHECK(activesense::zoom::expected_posterior_log_det(-60.0, 5.0) == -65.0);
  CHECK_FALSE(information_gain(Eigen::Matrix2d(-Eigen::Matrix2d::Identity()), Eigen::Matrix2d(Eigen::Matrix2d::Identity())).ok());
}

TEST_CASE("criterion: the classifier weight always penalises, the paper's product would reward in SI units",
          "[zoom][criterion]") {
  ClassifierWeight<double> w{true, 500.0, 20.0, 1000.0};
  CHECK(w(500.0) == 1.0);
  CHECK(w(519.0) == 1.0);
  CHECK(w(530.0) == 1000.0);
  w.pending = false;
  CHECK(w(900.0) == 1.0);
  // The numbers of docs/zoom.md: the tests' head fixating the target, position sd 3 cm, the
  // classifier wanting the left lens at 300. A at the classifier's level, B zoomed in further.
  const activesense::test::ZoomScene scene;
  auto in = scene.input(Eigen::Vector3d(3.0, 0.1, -0.3), 0.03);
  in.classifier = {true, 300.0, 10.0, 1000.0};
  const auto planner = scene.planner();
  const auto a = planner.evaluate(in, 300.0, 1000.0), b = planner.evaluate(in, 1000.0, 1000.0);
  INFO("A: E[g] " << a.expected_gain << ", score " << a.score << "; B: E[g] " << b.expected_gain << ", score "
                  << b.score);
  CHECK(b.expected_gain > a.expected_gain + 1.0);  // B brings more information: only w_c speaks for A
  // Ours: maximise E[g] / w_c: A wins.
  CHECK(a.score > b.score);
  CHECK(planner.plan(in).left_position == Approx(300.0).margin(10.0));
  // The paper's eq. (16) taken literally: minimise w_c (w1 log|P+| + w2 log|P-|) = w_c (log|P-| -
  // E[g]), with the prior of the 9-state filter (velocity and acceleration sd 0.1). In metres
  // log|P-| is negative and the product rewards the penalised B; in millimetres (the paper's
  // units) it is positive and A wins.
  for (const double unit : {1.0, 1000.0}) {
    Eigen::Matrix<double, 9, 1> sd;
    sd << 0.03, 0.03, 0.03, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1;
    const Eigen::Matrix<double, 9, 9> prior = (sd * unit).array().square().matrix().asDiagonal();
    const auto log_prior = activesense::core::log_det_spd(prior);
    REQUIRE(log_prior.ok());
    const double paper_a = (log_prior.value - a.expected_gain) * in.classifier(a.left_position);
    const double paper_b = (log_prior.value - b.expected_gain) * in.classifier(b.left_position);
    INFO("unit " << unit << ": log|P-| " << log_prior.value << ", paper's product A " << paper_a << ", B " << paper_b);
    CHECK((log_prior.value < 0.0) == (unit == 1.0));
    CHECK((paper_b < paper_a) == (unit == 1.0));
  }
  CHECK_THROWS_AS((ClassifierWeight<double>{true, 0.0, -1.0, 1000.0}.validate()), activesense::core::InvalidArgument);
}
