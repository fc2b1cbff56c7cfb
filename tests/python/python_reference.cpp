// The C++ side of the Python binding tests: runs an EKF sequence, zoom planner decisions and grip
// policy decisions on fixed inputs and prints every result with 17 significant digits, one record
// per line. tests/python/test_*.py run the same inputs through the bindings and require the same
// numbers, bit for bit.
//
//   python_reference ekf|zoom|grip
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "activesense/estimation/consistency.hpp"
#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/grip/monte_carlo.hpp"
#include "activesense/zoom/planner.hpp"
#include "activesense/zoom/visibility.hpp"

namespace {

using namespace activesense;

template <typename Derived>
void print_values(const Eigen::DenseBase<Derived>& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) std::printf(" %.17g", values(i));
}

// A target moving in front of a fixed head (baseline 0.3 m, fx 800 px), measured in both cameras
// with a deterministic perturbation; every fourth frame by the left camera only; frame 30 an
// outlier that the gate (chi2 0.999, 4 dof) rejects. Prints the measurements the filter got and
// the filter after each frame.
void run_ekf() {
  const geometry::StereoHead<double> head(0.3);
  const geometry::PinholeIntrinsicsd k{800.0, 800.0, 319.5, 239.5, 640, 480};
  const auto joints = head.fixate(Eigen::Vector3d(2.5, 0.2, -0.1)).joints;
  const auto cameras = head.cameras(joints, k, k);
  estimation::ConstantAccelerationModel<double> model{0.5};
  Eigen::Matrix<double, 9, 1> x0 = Eigen::Matrix<double, 9, 1>::Zero();
  x0.head<3>() << 2.5, 0.2, -0.1;
  Eigen::Matrix<double, 9, 1> variances;
  variances << 0.01, 0.01, 0.01, 0.25, 0.25, 0.25, 1.0, 1.0, 1.0;
  estimation::TargetFilter<double> filter(x0, variances.asDiagonal());
  const double dt = 0.04, gate = estimation::chi_square_quantile(0.999, 4.0);
  const Eigen::Matrix4d r = estimation::stereo_noise(0.5, 0.5);
  for (int frame = 1; frame <= 60; ++frame) {
    const double t = frame * dt;
    const Eigen::Vector3d truth(2.5 + 0.2 * t, 0.2 - 0.1 * t, -0.1 + 0.05 * std::sin(t));
    Eigen::Vector4d z = geometry::project(cameras, truth).pixels;
    for (int i = 0; i < 4; ++i) z(i) += 0.3 * std::sin(1.7 * frame + i);
    if (frame == 30) z(0) += 50.0;
    const auto predicted = model.predict(filter, dt);
    estimation::UpdateResult<double> update;
    if (frame % 4 == 0) {
      update = estimation::update_mono(filter, cameras.left, Eigen::Vector2d(z.head<2>()), Eigen::Matrix2d(r.topLeftCorner<2, 2>()),
                                       estimation::chi_square_quantile(0.999, 2.0));
    } else {
      update = estimation::update_stereo(filter, cameras, z, r, gate);
    }
    std::printf("z %d", frame);
    print_values(z);
    std::printf("\nfilter %d %d %d %.17g", frame, int(predicted), int(update.status), update.nis);
    print_values(filter.state());
    print_values(filter.covariance().reshaped());
    std::printf("\n");
  }
}

// The planner of the zoom tests' scene (baseline 0.3 m, two 10x lenses, fx 500 .. 5000 px) for a
// target at (3, 0.1, -0.3) m looked at 5 cm beside it, at several uncertainties, with and without
// a pending classification and a limited lens step.
void run_zoom() {
  const geometry::StereoHead<double> head(0.3);
  const auto lens = geometry::ZoomLensModeld::parametric({500.0, 500.0, 319.5, 239.5, 640, 480}, 10.0);
  zoom::ZoomPlannerParameters<double> limited;
  limited.max_position_step = 300.0;
  limited.min_visibility = 0.5;
  const zoom::ZoomPlanner<double> planners[2] = {{head, lens, lens}, {head, lens, lens, limited}};
  const Eigen::Vector3d target(3.0, 0.1, -0.3);
  int index = 0;
  for (int p = 0; p < 2; ++p) {
    for (const double sigma : {0.001, 0.01, 0.05, 0.2, 1.0}) {
      for (const bool pending : {false, true}) {
        zoom::ZoomPlanningInput<double> in;
        in.position = target;
        in.position_covariance = Eigen::Matrix3d::Identity() * (sigma * sigma);
        in.joints = head.fixate(target + Eigen::Vector3d(0.05, 0.05, 0.0)).joints;
        in.left_position = in.right_position = 200.0;
        in.classifier.pending = pending;
        in.classifier.preferred_left_position = 500.0;
        in.classifier.tolerance = 50.0;
        const auto d = planners[p].plan(in);
        std::printf("zoom %d %d %.17g %d %d %.17g %.17g %.17g %.17g %.17g\n", index++, p, sigma, int(pending),
                    int(d.status), d.left_position, d.right_position, d.expected_gain, d.score, d.visibility.both);
      }
    }
  }
  // The visibility estimator (4000 samples from std::mt19937_64(7)) on a strongly coupled
  // prediction near the left image's edge: Monte Carlo, linearised and nonlinear.
  std::mt19937_64 rng(7);
  const zoom::VisibilityEstimator<double> estimator(4000, rng);
  zoom::ObservationPrediction<double> prediction;
  prediction.mean << 600.0, 240.0, 330.0, 250.0;
  prediction.covariance << 900.0, 300.0, 850.0, 280.0, 300.0, 400.0, 290.0, 380.0, 850.0, 290.0, 900.0, 300.0, 280.0,
      380.0, 300.0, 400.0;
  const auto k = lens.intrinsics(0.0);
  const auto window = zoom::SensorWindow<double>::of(k, 8.0);
  const auto estimated = estimator.estimate(prediction, window, window);
  const auto cameras = head.cameras(head.fixate(target).joints, k, k);
  const auto nonlinear = estimator.monte_carlo_nonlinear(target, Eigen::Matrix3d::Identity() * 0.04, cameras, 0.5, 0.5,
                                                         window, window);
  for (const auto& v : {estimated, nonlinear}) {
    std::printf("visibility %d %.17g %.17g %.17g %.17g %.17g\n", int(v.method), v.both, v.left_only, v.right_only,
                v.none, v.cross_coupling);
  }
}

// A learner of two classes from fixed one-step episodes (ratings peaked at a grip direction per
// class), printed, and the policy's decisions at poses around the circle (class 2 has no samples).
void run_grip() {
  grip::MonteCarloLearner<double> learner;
  for (int i = 0; i < 36; ++i) {
    const double pose = 0.1 * i;
    for (int object_class = 0; object_class < 2; ++object_class) {
      for (const double action : {0.0, 1.0, 2.5, 4.0}) {
        const double best = object_class == 0 ? 1.0 : 4.0;
        const double theta = core::wrap_two_pi(pose + action);
        const double rating = 10.0 * std::exp(-std::pow(core::circular_distance(theta, best), 2.0));
        learner.add_episode({{object_class, pose, action, rating}});
        std::printf("episode %d %.17g %.17g %.17g\n", object_class, pose, action, rating);
      }
    }
  }
  const auto policy = learner.policy();
  int index = 0;
  for (int object_class = 0; object_class < 3; ++object_class) {
    for (const double pose : {0.0, 0.7, 2.0, 3.3, 5.9}) {
      const auto d = policy.decide({object_class, pose});
      std::printf("grip %d %d %.17g %d %.17g %.17g\n", index++, object_class, pose, int(d.status), d.action_rad,
                  d.value);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc == 2 ? argv[1] : "";
  if (what == "ekf") {
    run_ekf();
  } else if (what == "zoom") {
    run_zoom();
  } else if (what == "grip") {
    run_grip();
  } else {
    std::fprintf(stderr, "usage: python_reference ekf|zoom|grip\n");
    return 2;
  }
  return 0;
}
