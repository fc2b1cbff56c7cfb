// estimation/ and geometry/ microbenchmarks: one predict + one stereo update of the paper's
// 9-state filter, against cv::KalmanFilter with the same dimensions (9 states, 4 measurements)
// on the same data in the same binary; and the stereo projection with its Jacobian.
#include <random>
#include <vector>

#include <Eigen/Core>  // before OpenCV's Eigen bridge
#include <benchmark/benchmark.h>
#include <opencv2/core/eigen.hpp>
#include <opencv2/video/tracking.hpp>

#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "activesense/geometry/stereo_head.hpp"

namespace {

namespace as = activesense;

// A static target 3 m ahead, fixated by the head, observed with 0.5 px noise: 1024 frames.
template <typename S>
struct Scenario {
  as::geometry::StereoCameras<S> cameras;
  as::estimation::ConstantAccelerationModel<S> model{S(0.01)};
  Eigen::Matrix<S, 9, 1> x0;
  Eigen::Matrix<S, 9, 9> p0 = Eigen::Matrix<S, 9, 9>::Identity() * S(0.01);
  Eigen::Matrix<S, 4, 4> r = as::estimation::stereo_noise(S(0.5), S(0.5));
  std::vector<Eigen::Matrix<S, 4, 1>> measurements;
  S dt = S(0.04);

  Scenario() {
    const as::geometry::StereoHead<S> head(S(0.3));
    const as::geometry::PinholeIntrinsics<S> k{S(800), S(800), S(319.5), S(239.5), 640, 480};
    const Eigen::Matrix<S, 3, 1> target(S(3), S(0.2), S(-0.4));
    cameras = head.cameras(head.fixate(target).joints, k, k);
    x0.setZero();
    x0.template head<3>() = target + Eigen::Matrix<S, 3, 1>(S(0.05), S(-0.03), S(0.02));
    Eigen::Matrix<S, 9, 1> truth = Eigen::Matrix<S, 9, 1>::Zero();
    truth.template head<3>() = target;
    const Eigen::Matrix<S, 4, 1> exact = as::estimation::stereo_measurement(cameras, truth).predicted;
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 0.5);
    for (int i = 0; i < 1024; ++i) {
      measurements.push_back(exact + Eigen::Matrix<S, 4, 1>(S(noise(rng)), S(noise(rng)), S(noise(rng)), S(noise(rng))));
    }
  }
};

template <typename S>
void BM_Ekf_PredictUpdate(benchmark::State& state) {
  const Scenario<S> s;
  as::estimation::TargetFilter<S> filter(s.x0, s.p0);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == s.measurements.size()) {
      filter.reset(s.x0, s.p0);
      i = 0;
    }
    s.model.predict(filter, s.dt);
    benchmark::DoNotOptimize(as::estimation::update_stereo(filter, s.cameras, s.measurements[i++], s.r));
  }
}

// cv::KalmanFilter is linear: its H is set from the same stereo Jacobian every frame (what an
// EKF built on it has to do), and it predicts the measurement as H x.
void BM_Peer_OpenCvKalman(benchmark::State& state) {
  const Scenario<double> s;
  const auto reset = [&](cv::KalmanFilter& kf) {
    kf.init(9, 4, 0, CV_64F);
    cv::eigen2cv(Eigen::Matrix<double, 9, 9>(as::estimation::ConstantAccelerationModel<double>::transition(s.dt)),
                 kf.transitionMatrix);
    cv::eigen2cv(Eigen::Matrix<double, 9, 9>(s.model.process_noise(s.dt)), kf.processNoiseCov);
    cv::eigen2cv(s.r, kf.measurementNoiseCov);
    cv::eigen2cv(s.p0, kf.errorCovPost);
    cv::eigen2cv(s.x0, kf.statePost);
  };
  cv::KalmanFilter kf;
  reset(kf);
  std::size_t i = 0;
  cv::Mat z(4, 1, CV_64F);
  for (auto _ : state) {
    if (i == s.measurements.size()) {
      reset(kf);
      i = 0;
    }
    const cv::Mat& predicted = kf.predict();
    Eigen::Matrix<double, 9, 1> x;
    cv::cv2eigen(predicted, x);
    const auto m = as::estimation::stereo_measurement(s.cameras, x);
    cv::eigen2cv(m.jacobian, kf.measurementMatrix);
    cv::eigen2cv(s.measurements[i++], z);
    benchmark::DoNotOptimize(kf.correct(z).ptr<double>());
  }
}

template <typename S>
void BM_Stereo_ProjectWithJacobian(benchmark::State& state) {
  const Scenario<S> s;
  Eigen::Matrix<S, 3, 1> point = s.x0.template head<3>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(as::geometry::project(s.cameras, point));
    point.x() += S(1e-7);
  }
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Ekf_PredictUpdate, double);
BENCHMARK_TEMPLATE(BM_Ekf_PredictUpdate, float);
BENCHMARK(BM_Peer_OpenCvKalman);
BENCHMARK_TEMPLATE(BM_Stereo_ProjectWithJacobian, double);
BENCHMARK_TEMPLATE(BM_Stereo_ProjectWithJacobian, float);

BENCHMARK_MAIN();
