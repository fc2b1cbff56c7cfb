// core/ microbenchmarks: the log-determinant of a 9x9 covariance by Cholesky (what the zoom
// planner and the entropy of eq. (2) use) against the naive peer, log(det(P)) by LU.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include "activesense/core/gaussian.hpp"

namespace {

template <typename S>
Eigen::Matrix<S, 9, 9> covariance() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 9, 9> a;
  for (int i = 0; i < 81; ++i) a(i) = normal(rng);
  return ((a * a.transpose() + 9.0 * Eigen::Matrix<double, 9, 9>::Identity()) * 1e-4).cast<S>();
}

template <typename S>
void BM_LogDetSpd_Cholesky(benchmark::State& state) {
  const Eigen::Matrix<S, 9, 9> p = covariance<S>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(activesense::core::log_det_spd(p));
  }
}

template <typename S>
void BM_Peer_LogOfDeterminantLU(benchmark::State& state) {
  const Eigen::Matrix<S, 9, 9> p = covariance<S>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(std::log(p.determinant()));
  }
}

}  // namespace

BENCHMARK_TEMPLATE(BM_LogDetSpd_Cholesky, double);
BENCHMARK_TEMPLATE(BM_LogDetSpd_Cholesky, float);
BENCHMARK_TEMPLATE(BM_Peer_LogOfDeterminantLU, double);
BENCHMARK_TEMPLATE(BM_Peer_LogOfDeterminantLU, float);

BENCHMARK_MAIN();
