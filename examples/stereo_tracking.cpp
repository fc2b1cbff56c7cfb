// stereo_tracking: the paper's section 2.1 without images. A simulated stereo head (shared tilt,
// two vergences, 10x zoom lenses) watches a target that approaches it on a wavy path; noisy
// image positions from both cameras are fused by the 9-state EKF, the gaze follows the estimate
// with speed-limited joints, and the zoom planner (eq. (5)) chooses both focal lengths every
// frame, the lenses following at a limited speed (or, with --fixed-zoom, a fixed focal length).
// Prints the estimate against the truth.
//
//   stereo_tracking [--seed N] [--seconds S] [--fixed-zoom] [--focal-px F] [--sigma-px P]
#include <cmath>
#include <cstdio>
#include <random>

#include <CLI/CLI.hpp>

#include "activesense/activesense.hpp"
#include "program.hpp"

namespace as = activesense;
using Vec3 = Eigen::Vector3d;

namespace {

// Moves each joint toward its goal by at most max_step.
as::geometry::HeadJointState<double> step_toward(const as::geometry::HeadJointState<double>& from,
                                                 const as::geometry::HeadJointState<double>& to, double max_step) {
  const auto clamp = [max_step](double a, double b) { return a + std::clamp(b - a, -max_step, max_step); };
  return {clamp(from.tilt_rad, to.tilt_rad), clamp(from.vergence_left_rad, to.vergence_left_rad),
          clamp(from.vergence_right_rad, to.vergence_right_rad)};
}

int run(int argc, char** argv) {
  CLI::App app{"Stereo EKF tracking of a simulated approaching target (paper section 2.1)"};
  std::uint64_t seed = 1;
  double seconds = 12.0, focal_px = 1200.0, sigma_px = 0.5;
  bool fixed_zoom = false;
  app.add_option("--seed", seed, "random seed");
  app.add_flag("--fixed-zoom", fixed_zoom, "keep both lenses at --focal-px instead of planning the zoom");
  app.add_option("--seconds", seconds, "duration of the run")->check(CLI::Range(0.1, 600.0));
  app.add_option("--focal-px", focal_px, "focal length of both cameras (fixed zoom, and at the start), pixels")
      ->check(CLI::Range(500.0, 5000.0));
  app.add_option("--sigma-px", sigma_px, "pixel noise of the trackers")->check(CLI::Range(0.01, 10.0));
  if (const auto status = program::parse(app, argc, argv)) return *status;

  const double dt = 0.04;  // 25 Hz
  const as::geometry::StereoHead<double> head(0.3);
  const auto lens = as::geometry::ZoomLensModeld::parametric({500, 500, 319.5, 239.5, 640, 480}, 10.0, 1000.0, 11,
                                                             sigma_px);
  double zoom_left = lens.focal_to_position(focal_px), zoom_right = zoom_left;
  as::zoom::ZoomPlannerParameters<double> planning;
  planning.max_position_step = 400.0 * dt;  // the lens motor: 400 units (0.4 of its range) per second
  planning.min_visibility = 0.99;           // a safety margin against the joints' lag
  const as::zoom::ZoomPlanner<double> planner(head, lens, lens, planning);
  const as::estimation::ConstantAccelerationModel<double> model{0.05};
  const double gate = as::estimation::chi_square_quantile(0.999, 4);
  const double max_joint_step = as::core::deg_to_rad(60.0) * dt;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);

  const auto truth_at = [](double t) {
    return Vec3(4.0 - 0.25 * t, 0.3 * std::sin(0.5 * t), -0.4 + 0.05 * std::sin(0.9 * t));
  };
  const auto observe = [&](const as::geometry::StereoCameras<double>& cameras, const Vec3& p, bool& left, bool& right) {
    const auto projection = as::geometry::project(cameras, p);
    Eigen::Vector4d z = projection.pixels;
    for (int i = 0; i < 4; ++i) z(i) += noise(rng);
    left = projection.ok() && cameras.left.intrinsics.contains(z(0), z(1));
    right = projection.ok() && cameras.right.intrinsics.contains(z(2), z(3));
    return z;
  };

  // Start: the head fixates the target roughly (as after a target selection), both trackers see it.
  auto joints = head.fixate(truth_at(0.0) + Vec3(0.1, -0.05, 0.03)).joints;
  auto cameras = head.cameras(joints, lens.intrinsics(zoom_left), lens.intrinsics(zoom_right));
  bool left = false, right = false;
  const Eigen::Vector4d z0 = observe(cameras, truth_at(0.0), left, right);
  const auto t0 = as::geometry::triangulate(cameras, Eigen::Vector2d(z0.head<2>()), Eigen::Vector2d(z0.tail<2>()),
                                            sigma_px, sigma_px);
  if (!left || !right || !t0.ok()) {
    std::fprintf(stderr, "stereo_tracking: the target is not visible at the start\n");
    return 1;
  }
  Eigen::Matrix<double, 9, 1> x0 = Eigen::Matrix<double, 9, 1>::Zero();
  x0.head<3>() = t0.point;
  Eigen::Matrix<double, 9, 9> p0 = Eigen::Matrix<double, 9, 9>::Identity() * 0.25;
  p0.topLeftCorner<3, 3>() = t0.covariance;
  as::estimation::TargetFilter<double> filter(x0, p0);

  std::printf("stereo_tracking: baseline 0.30 m, %s, pixel noise %.2f px, 25 Hz, seed %llu\n",
              fixed_zoom ? ("fixed focal length " + std::to_string(int(focal_px)) + " px").c_str()
                         : "zoom planning (eq. (5)), 10x lenses 500..5000 px",
              sigma_px, static_cast<unsigned long long>(seed));
  std::printf("%6s %9s %9s %10s %12s %14s %8s %8s %8s\n", "t_s", "depth_m", "est_m", "error_mm", "sigma_pos_mm",
              "entropy_pos", "cameras", "fxL_px", "fxR_px");
  double squared_error_sum = 0.0;
  int frames = 0, stereo_updates = 0, mono_updates = 0, gated = 0;
  for (double t = dt; t <= seconds + 1e-9; t += dt) {
    const Vec3 truth = truth_at(t);
    model.predict(filter, dt);
    joints = step_toward(joints, head.fixate(Vec3(filter.state().head<3>())).joints, max_joint_step);
    if (!fixed_zoom) {
      // Eq. (5) on the predicted belief: the zoom for this frame's observation.
      as::zoom::ZoomPlanningInput<double> in;
      in.position = filter.state().head<3>();
      in.position_covariance = filter.covariance().topLeftCorner<3, 3>();
      in.joints = joints;
      in.left_position = zoom_left;
      in.right_position = zoom_right;
      const auto decision = planner.plan(in);
      if (decision.ok()) {
        zoom_left = decision.left_position;
        zoom_right = decision.right_position;
      }
    }
    cameras = head.cameras(joints, lens.intrinsics(zoom_left), lens.intrinsics(zoom_right));
    const Eigen::Matrix4d r = as::estimation::stereo_noise(lens.sigma_px(zoom_left), lens.sigma_px(zoom_right));
    const Eigen::Vector4d z = observe(cameras, truth, left, right);
    as::estimation::UpdateResult<double> update;
    if (left && right) {
      update = as::estimation::update_stereo(filter, cameras, z, r, gate);
      stereo_updates += update.accepted();
    } else if (left || right) {
      const Eigen::Matrix2d r2 = Eigen::Matrix2d::Identity() * sigma_px * sigma_px;
      update = as::estimation::update_mono(filter, left ? cameras.left : cameras.right,
                                           Eigen::Vector2d(left ? z.head<2>() : z.tail<2>()), r2,
                                           as::estimation::chi_square_quantile(0.999, 2));
      mono_updates += update.accepted();
    }
    gated += update.status == as::estimation::UpdateStatus::gated_out;
    const Vec3 estimate = filter.state().head<3>();
    const double error = (estimate - truth).norm();
    squared_error_sum += error * error;
    ++frames;
    if (frames % 25 == 0) {
      const Eigen::Matrix3d p_position = filter.covariance().topLeftCorner<3, 3>();
      const auto entropy = as::core::gaussian_entropy(p_position);
      std::printf("%6.2f %9.3f %9.3f %10.2f %12.2f %14.3f %8s %8.0f %8.0f\n", t, truth.norm(), estimate.norm(),
                  1000.0 * error, 1000.0 * std::sqrt(p_position.trace()), entropy.value,
                  left && right ? "both" : (left ? "left" : (right ? "right" : "none")), cameras.left.intrinsics.fx,
                  cameras.right.intrinsics.fx);
    }
  }
  std::printf("frames %d: %d stereo updates, %d one-camera updates, %d gated out; RMS position error %.2f mm\n",
              frames, stereo_updates, mono_updates, gated, 1000.0 * std::sqrt(squared_error_sum / frames));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("stereo_tracking", [&] { return run(argc, argv); });
}
