// zoom/ microbenchmarks: a full zoom decision (N x N candidates plus refinement) with the fast
// paired visibility; the visibility alone, paired and by Monte Carlo; and the naive peer in the
// same binary on the same belief: a full 9x9 Joseph update per candidate and a Monte Carlo
// visibility with fresh samples per candidate.
#include <random>

#include <benchmark/benchmark.h>

#include "activesense/estimation/ekf.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "activesense/zoom/planner.hpp"

namespace {

namespace as = activesense;

struct Scene {
  as::geometry::StereoHead<double> head{0.3};
  as::geometry::ZoomLensModeld lens = as::geometry::ZoomLensModeld::parametric({500, 500, 319.5, 239.5, 640, 480}, 10.0);
  Eigen::Vector3d target{3.0, 0.1, -0.3};
  as::zoom::ZoomPlanningInput<double> input;

  Scene() {
    input.position = target;
    input.position_covariance = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
    input.position_covariance(0, 0) = 0.08 * 0.08;  // depth is the least certain
    input.joints = head.fixate(target).joints;
    input.left_position = input.right_position = 300.0;
  }
};

void BM_Zoom_Plan(benchmark::State& state) {
  const Scene scene;
  as::zoom::ZoomPlannerParameters<double> p;
  p.grid_size = int(state.range(0));
  const as::zoom::ZoomPlanner<double> planner(scene.head, scene.lens, scene.lens, p);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(scene.input));
}

as::zoom::ObservationPrediction<double> prediction(const Scene& scene, as::geometry::StereoCameras<double>& cameras) {
  const auto k = scene.lens.intrinsics(700.0);
  cameras = scene.head.cameras(scene.input.joints, k, k);
  const auto p = as::geometry::project(cameras, scene.target);
  return {p.pixels, p.jacobian * scene.input.position_covariance * p.jacobian.transpose() + Eigen::Matrix4d::Identity() * 0.25};
}

void BM_Visibility_Paired(benchmark::State& state) {
  const Scene scene;
  as::geometry::StereoCameras<double> cameras;
  const auto o = prediction(scene, cameras);
  const auto window = as::zoom::SensorWindow<double>::of(cameras.left.intrinsics, 8.0);
  for (auto _ : state) benchmark::DoNotOptimize(as::zoom::paired_visibility(o, window, window));
}

void BM_Visibility_MonteCarlo(benchmark::State& state) {
  const Scene scene;
  as::geometry::StereoCameras<double> cameras;
  const auto o = prediction(scene, cameras);
  const auto window = as::zoom::SensorWindow<double>::of(cameras.left.intrinsics, 8.0);
  std::mt19937_64 rng(1);
  const as::zoom::VisibilityEstimator<double> estimator(int(state.range(0)), rng);
  for (auto _ : state) benchmark::DoNotOptimize(estimator.monte_carlo(o, window, window));
}

// The naive decision: per candidate, the full 9-state posterior by a Joseph update, its 9x9
// log-determinant, and a visibility from 1000 fresh samples.
void BM_Peer_NaiveFullUpdate(benchmark::State& state) {
  const Scene scene;
  const int n = int(state.range(0));
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  x.head<3>() = scene.target;
  Eigen::Matrix<double, 9, 9> p = Eigen::Matrix<double, 9, 9>::Identity() * 0.01;
  p.topLeftCorner<3, 3>() = scene.input.position_covariance;
  const as::estimation::TargetFilter<double> filter(x, p);
  const double prior = as::core::log_det_spd(p).value;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal;
  for (auto _ : state) {
    double best = -1e300;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double zl = 1000.0 * i / (n - 1), zr = 1000.0 * j / (n - 1);
        const auto kl = scene.lens.intrinsics(zl), kr = scene.lens.intrinsics(zr);
        const auto cameras = scene.head.cameras(scene.input.joints, kl, kr);
        const auto m = as::estimation::stereo_measurement(cameras, x);
        const Eigen::Matrix4d r = as::estimation::stereo_noise(0.5, 0.5);
        const auto posterior = filter.hypothetical_posterior(m.jacobian, r);
        const double gain = prior - as::core::log_det_spd(posterior.covariance).value;
        const Eigen::Matrix4d s = m.jacobian * p * m.jacobian.transpose() + r;
        const Eigen::Matrix4d l = Eigen::LLT<Eigen::Matrix4d>(s).matrixL();
        const auto wl = as::zoom::SensorWindow<double>::of(kl, 8.0), wr = as::zoom::SensorWindow<double>::of(kr, 8.0);
        int visible = 0;
        for (int k = 0; k < 1000; ++k) {
          const Eigen::Vector4d o = m.predicted + l * Eigen::Vector4d(normal(rng), normal(rng), normal(rng), normal(rng));
          visible += wl.contains(o(0), o(1)) && wr.contains(o(2), o(3));
        }
        best = std::max(best, visible / 1000.0 * gain);
      }
    }
    benchmark::DoNotOptimize(best);
  }
}

}  // namespace

BENCHMARK(BM_Zoom_Plan)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Visibility_Paired);
BENCHMARK(BM_Visibility_MonteCarlo)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Peer_NaiveFullUpdate)->Arg(32)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
