#include "activesense/estimation/stereo_measurement.hpp"

#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>

#include "activesense/estimation/consistency.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/triangulation.hpp"
#include "support/numeric_jacobian.hpp"

using activesense::core::deg_to_rad;
using activesense::estimation::ConstantAccelerationModel;
using activesense::estimation::mono_measurement;
using activesense::estimation::normalised_error_squared;
using activesense::estimation::stereo_measurement;
using activesense::estimation::stereo_noise;
using activesense::estimation::TargetFilter;
using activesense::estimation::update_mono;
using activesense::estimation::update_stereo;
using activesense::estimation::UpdateStatus;
using activesense::geometry::HeadJointState;
using activesense::geometry::PinholeIntrinsics;
using activesense::geometry::StereoHead;

TEST_CASE("stereo measurement: the 4x9 and 2x9 Jacobians equal central differences", "[estimation][stereo_measurement]") {
  const StereoHead<double> head(0.3);
  const PinholeIntrinsics<double> kl{2000, 2000, 320, 240, 640, 480}, kr{600, 600, 330, 230, 640, 480};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 9, 1> x;
    x << 1.5 + 3.0 * (unit(rng) + 1.0), 0.8 * unit(rng), 0.6 * unit(rng), Eigen::Matrix<double, 6, 1>::Random();
    auto q = head.fixate(Eigen::Vector3d(x.head<3>())).joints;
    q.tilt_rad += 0.1 * unit(rng);
    q.vergence_left_rad += 0.1 * unit(rng);
    const auto cameras = head.cameras(q, kl, kr);
    const auto m = stereo_measurement(cameras, x);
    REQUIRE(m.ok());
    const auto h = [&](const Eigen::Matrix<double, 9, 1>& s) { return stereo_measurement(cameras, s).predicted; };
    REQUIRE(activesense::test::relative_error(m.jacobian, activesense::test::numeric_jacobian<4, 9>(h, x)) < 1e-6);
    CHECK(m.jacobian.rightCols<6>().isZero());
    const auto mono = mono_measurement(cameras.right, x);
    REQUIRE(mono.ok());
    const auto h_mono = [&](const Eigen::Matrix<double, 9, 1>& s) { return mono_measurement(cameras.right, s).predicted; };
    REQUIRE(activesense::test::relative_error(mono.jacobian, activesense::test::numeric_jacobian<2, 9>(h_mono, x)) < 1e-6);
    CHECK(mono.predicted == m.predicted.tail<2>());
  }
}

namespace {

// One Monte Carlo run of the stereo head watching a target whose motion is drawn from the
// filter's own white-jerk model, so that a consistent filter has NEES ~ chi2(9), NIS ~ chi2(4).
struct ConsistencyRun {
  std::vector<double> nees;
  std::vector<double> nis;
};

ConsistencyRun run_filter(std::uint64_t seed, double jerk_psd, const Eigen::Vector3d& start,
                          const Eigen::Vector3d& start_velocity_sd, int steps) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const double dt = 0.04, sigma_px = 0.5;
  const StereoHead<double> head(0.3);
  const PinholeIntrinsics<double> k{800, 800, 319.5, 239.5, 640, 480};
  const auto cameras = head.cameras(head.fixate(start).joints, k, k);
  const ConstantAccelerationModel<double> model{jerk_psd};
  const Eigen::Matrix4d r = stereo_noise(sigma_px, sigma_px);
  const auto noisy_pixels = [&](const Eigen::Matrix<double, 9, 1>& truth) {
    Eigen::Vector4d z = stereo_measurement(cameras, truth).predicted;
    for (int i = 0; i < 4; ++i) z(i) += sigma_px * normal(rng);
    return z;
  };

  // The prior on velocity and acceleration, and the truth drawn from it.
  Eigen::Matrix<double, 9, 1> truth = Eigen::Matrix<double, 9, 1>::Zero();
  truth.head<3>() = start;
  Eigen::Matrix<double, 9, 9> p0 = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < 3; ++i) {
    p0(3 + i, 3 + i) = start_velocity_sd(i) * start_velocity_sd(i);
    p0(6 + i, 6 + i) = 0.02 * 0.02;
    truth(3 + i) = start_velocity_sd(i) * normal(rng);
    truth(6 + i) = 0.02 * normal(rng);
  }
  // Initialise the position from a triangulated first measurement.
  const Eigen::Vector4d z0 = noisy_pixels(truth);
  const auto t0 = activesense::geometry::triangulate(cameras, Eigen::Vector2d(z0.head<2>()), Eigen::Vector2d(z0.tail<2>()),
                                                     sigma_px, sigma_px);
  REQUIRE(t0.ok());
  Eigen::Matrix<double, 9, 1> x0 = Eigen::Matrix<double, 9, 1>::Zero();
  x0.head<3>() = t0.point;
  p0.topLeftCorner<3, 3>() = t0.covariance;
  TargetFilter<double> filter(x0, p0);

  const Eigen::Matrix<double, 9, 9> process_sqrt = Eigen::LLT<Eigen::Matrix<double, 9, 9>>(model.process_noise(dt)).matrixL();
  const auto transition = ConstantAccelerationModel<double>::transition(dt);
  ConsistencyRun run;
  for (int step = 0; step < steps; ++step) {
    Eigen::Matrix<double, 9, 1> w;
    for (int i = 0; i < 9; ++i) w(i) = normal(rng);
    truth = transition * truth + process_sqrt * w;
    REQUIRE(model.predict(filter, dt) == activesense::estimation::PredictStatus::ok);
    const auto update = update_stereo(filter, cameras, noisy_pixels(truth), r);
    REQUIRE(update.accepted());
    run.nis.push_back(update.nis);
    const auto nees = normalised_error_squared(Eigen::Matrix<double, 9, 1>(filter.state() - truth), filter.covariance());
    REQUIRE(nees.ok());
    run.nees.push_back(nees.value);
  }
  return run;
}

// For each time step, the average over runs must lie in the 95 % band of chi2(runs * dim) / runs;
// a consistent filter misses it at about 5 % of the steps. Requiring 85 % leaves room for the
// binomial scatter (sd 2.2 % at 100 steps) and the EKF's linearisation, and fails a filter whose
// covariance is off by a few tens of percent. The grand average (over runs and steps) must lie
// in the band for `runs` samples, which is wider than its true spread and so conservative.
void check_consistency(double jerk_psd, const Eigen::Vector3d& start, const Eigen::Vector3d& velocity_sd) {
  const int runs = 50, steps = 100;
  std::vector<ConsistencyRun> results;
  for (int run = 0; run < runs; ++run) results.push_back(run_filter(1000 + run, jerk_psd, start, velocity_sd, steps));
  const auto nees_band = activesense::estimation::average_consistency_band(9, runs, 0.95);
  const auto nis_band = activesense::estimation::average_consistency_band(4, runs, 0.95);
  int nees_inside = 0, nis_inside = 0;
  double nees_total = 0.0, nis_total = 0.0;
  for (int step = 0; step < steps; ++step) {
    double nees = 0.0, nis = 0.0;
    for (const auto& run : results) {
      nees += run.nees[step];
      nis += run.nis[step];
    }
    nees_inside += nees_band.contains(nees / runs);
    nis_inside += nis_band.contains(nis / runs);
    nees_total += nees;
    nis_total += nis;
  }
  INFO("average NEES " << nees_total / (runs * steps) << " in [" << nees_band.lower << ", " << nees_band.upper
                       << "] at " << nees_inside << " of " << steps << " steps");
  INFO("average NIS " << nis_total / (runs * steps) << " in [" << nis_band.lower << ", " << nis_band.upper << "] at "
                      << nis_inside << " of " << steps << " steps");
  CHECK(nees_inside >= 85);
  CHECK(nis_inside >= 85);
  CHECK(nees_band.contains(nees_total / (runs * steps)));
  CHECK(nis_band.contains(nis_total / (runs * steps)));
}

}  // namespace

TEST_CASE("stereo filter is consistent on a static target (NEES, NIS, 50 runs x 100 steps)",
          "[estimation][stereo_measurement][consistency]") {
  check_consistency(1e-6, Eigen::Vector3d(3.0, 0.2, -0.4), Eigen::Vector3d::Constant(1e-3));
}

TEST_CASE("stereo filter is consistent on a moving target (NEES, NIS, 50 runs x 100 steps)",
          "[estimation][stereo_measurement][consistency]") {
  check_consistency(0.05, Eigen::Vector3d(2.5, -0.3, -0.2), Eigen::Vector3d(0.2, 0.1, 0.02));
}

TEST_CASE("stereo filter in float: 20,000 steps keep the covariance symmetric positive definite",
          "[estimation][stereo_measurement]") {
  using Vec3 = Eigen::Vector3f;
  const StereoHead<float> head(0.3f);
  const PinholeIntrinsics<float> k{800.0f, 800.0f, 319.5f, 239.5f, 640, 480};
  const Vec3 target(3.0f, 0.2f, -0.4f);
  const auto cameras = head.cameras(head.fixate(target).joints, k, k);
  const ConstantAccelerationModel<float> model{1e-4f};
  Eigen::Matrix<float, 9, 1> x0 = Eigen::Matrix<float, 9, 1>::Zero();
  x0.head<3>() = target + Vec3(0.05f, -0.02f, 0.01f);
  Eigen::Matrix<float, 9, 9> p0 = Eigen::Matrix<float, 9, 9>::Identity() * 0.01f;
  TargetFilter<float> filter(x0, p0);
  const Eigen::Matrix4f r = stereo_noise(0.5f, 0.5f);
  std::mt19937_64 rng(77);
  std::normal_distribution<float> noise(0.0f, 0.5f);
  Eigen::Matrix<float, 9, 1> truth = Eigen::Matrix<float, 9, 1>::Zero();
  truth.head<3>() = target;
  const Eigen::Vector4f exact = stereo_measurement(cameras, truth).predicted;
  int failures = 0;
  for (int step = 0; step < 20000; ++step) {
    REQUIRE(model.predict(filter, 0.04f) == activesense::estimation::PredictStatus::ok);
    const Eigen::Vector4f z = exact + Eigen::Vector4f(noise(rng), noise(rng), noise(rng), noise(rng));
    failures += !update_stereo(filter, cameras, z, r).accepted();
    const auto& p = filter.covariance();
    REQUIRE(p == p.transpose());
    REQUIRE(Eigen::LLT<Eigen::Matrix<float, 9, 9>>(p).info() == Eigen::Success);
  }
  CHECK(failures == 0);
  CHECK((filter.state().head<3>() - target).norm() < 0.01f);
}

TEMPLATE_TEST_CASE("stereo measurement: a state behind the cameras is rejected", "[estimation][stereo_measurement]", float,
                   double) {
  using S = TestType;
  const StereoHead<S> head(S(0.3));
  const PinholeIntrinsics<S> k;
  const auto cameras = head.cameras(HeadJointState<S>{}, k, k);
  Eigen::Matrix<S, 9, 1> x = Eigen::Matrix<S, 9, 1>::Zero();
  x(0) = S(-2);
  TargetFilter<S> filter(x, Eigen::Matrix<S, 9, 9>::Identity());
  const auto result = update_stereo(filter, cameras, Eigen::Matrix<S, 4, 1>(Eigen::Matrix<S, 4, 1>::Constant(S(300))),
                                    stereo_noise(S(1), S(1)));
  CHECK(result.status == UpdateStatus::invalid_input);
  CHECK(update_mono(filter, cameras.left, Eigen::Matrix<S, 2, 1>(Eigen::Matrix<S, 2, 1>::Constant(S(300))),
                    Eigen::Matrix<S, 2, 2>(Eigen::Matrix<S, 2, 2>::Identity()))
            .status == UpdateStatus::invalid_input);
  CHECK(filter.state() == x);
}
