// The per-run calibration error of the simulated head and lenses: drawn with the set spreads,
// ideal when asked, hidden from the devices (which report the nominal models), and with the
// default toe-in the triangulated distance is too long, more so the farther the object (the
// paper's Fig. 8).
#include <catch2/catch.hpp>

#include <cstdio>

#include "activesense/geometry/triangulation.hpp"
#include "activesense/sim/calibration_error.hpp"
#include "activesense/sim/devices.hpp"

namespace as = activesense;
using as::geometry::Side;

namespace test_calibration_error {

double yaw_of(const Eigen::Isometry3d& mount) { return std::atan2(mount.linear()(1, 0), mount.linear()(0, 0)); }

struct Spread {
  double mean = 0.0, sd = 0.0;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  for (const double x : v) s.mean += x / double(v.size());
  for (const double x : v) s.sd += (x - s.mean) * (x - s.mean) / double(v.size() - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}

as::geometry::ZoomLensModel<double> design() {
  return as::geometry::ZoomLensModel<double>::parametric({500.0, 500.0, 319.5, 239.5, 640, 480}, 10.0, 1000.0, 11);
}

// The distance to the object's axis triangulated with the nominal models from where the object's
// centre appears in both (true) images, minus the true distance; the robot `distance_m` from the
// object, the head fixated on it by the nominal model, both lenses at motor position 500.
double distance_error(as::sim::WorldParameters p, double distance_m) {
  p.robot.encoder_noise_rad = 0.0;
  p.robot_start = {-(distance_m + p.robot.head_in_base_m.x()), 0.0, 0.0};
  as::sim::World world(p);
  world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
  world.command_lens(Side::left, 500.0);
  world.command_lens(Side::right, 500.0);
  for (int i = 0; i < 80; ++i) world.step();
  const auto t = world.truth();
  Eigen::Vector2d seen[2];
  for (int i = 0; i < 2; ++i) {
    const as::sim::WorldCamera lens{Eigen::Isometry3d::Identity(), t.cameras[i].intrinsics, t.distortion_k1[i]};
    seen[i] = lens.pixel(t.cameras[i].head_from_camera.inverse() * t.object_in_head);
  }
  const auto cameras = world.head_model().cameras(world.head_reading().joints,
                                                  world.lens_model(Side::left).intrinsics(world.lens_position(Side::left)),
                                                  world.lens_model(Side::right).intrinsics(world.lens_position(Side::right)));
  const auto estimate = as::geometry::triangulate(cameras, seen[0], seen[1]);
  REQUIRE(estimate.ok());
  return std::hypot(estimate.point.x(), estimate.point.y()) - std::hypot(t.object_in_head.x(), t.object_in_head.y());
}

}  // namespace test_calibration_error

using namespace test_calibration_error;

TEST_CASE("calibration error: the true head is drawn with the set toe-in and spreads, or ideal") {
  const as::geometry::StereoHead<double> nominal(0.30);
  const as::sim::HeadCalibrationError error;
  std::mt19937_64 rng(5);
  std::vector<double> left_yaw, right_yaw, baseline, tilt_offset, centre_x;
  for (int i = 0; i < 1000; ++i) {
    const auto head = as::sim::draw_true_head(nominal, error, rng);
    left_yaw.push_back(yaw_of(head.head.mount(Side::left)));
    right_yaw.push_back(yaw_of(head.head.mount(Side::right)));
    baseline.push_back(head.head.baseline_m());
    tilt_offset.push_back(head.encoder_offset_rad.tilt_rad);
    centre_x.push_back(head.head.mount(Side::left).translation().x());
  }
  // 1000 draws: the mean is within 4 standard errors, the sd within 10 % (4.5 of its standard errors).
  const double se = 1.0 / std::sqrt(1000.0);
  CHECK(spread(left_yaw).mean == Approx(-error.vergence_toe_in_rad).margin(4.0 * se * error.vergence_offset_sd_rad));
  CHECK(spread(right_yaw).mean == Approx(error.vergence_toe_in_rad).margin(4.0 * se * error.vergence_offset_sd_rad));
  CHECK(spread(left_yaw).sd == Approx(error.vergence_offset_sd_rad).epsilon(0.1));
  CHECK(spread(baseline).mean == Approx(0.30).margin(4.0 * se * error.baseline_error_sd_m));
  CHECK(spread(baseline).sd == Approx(error.baseline_error_sd_m).epsilon(0.1));
  CHECK(spread(tilt_offset).sd == Approx(error.encoder_offset_sd_rad).epsilon(0.1));
  CHECK(spread(centre_x).sd == Approx(error.optical_centre_offset_sd_m).epsilon(0.1));

  const auto ideal = as::sim::draw_true_head(nominal, as::sim::HeadCalibrationError::ideal(), rng);
  CHECK(ideal.head.baseline_m() == 0.30);
  CHECK(ideal.head.mount(Side::left).matrix() == Eigen::Matrix4d::Identity());
  CHECK(ideal.head.mount(Side::right).matrix() == Eigen::Matrix4d::Identity());
  CHECK(ideal.encoder_offset_rad.vergence_left_rad == 0.0);

  as::sim::HeadCalibrationError bad;
  bad.tilt_offset_sd_rad = -1.0;
  CHECK_THROWS_WITH(as::sim::draw_true_head(nominal, bad, rng), Catch::Contains("tilt_offset_sd_rad"));
}

TEST_CASE("calibration error: the true lens' principal point travels with the zoom, the table errs per row") {
  const auto lens = design();
  const as::sim::LensCalibrationError error;
  std::mt19937_64 rng(6);
  std::vector<double> travel, focal, centre_wide, centre_long, k1;
  for (int i = 0; i < 300; ++i) {
    const auto draw = as::sim::draw_lens(lens, error, rng);
    const auto truth = draw.truth.table(), table = draw.calibration.table();
    travel.push_back(truth.back().cx - truth.front().cx);
    for (std::size_t row = 0; row < truth.size(); ++row) {
      focal.push_back(truth[row].fx / table[row].fx - 1.0);
      CHECK(truth[row].fx == lens.table()[row].fx);  // the design's focal lengths are the truth's
    }
    centre_wide.push_back(table.front().cx - truth.front().cx);
    centre_long.push_back(table.back().cx - truth.back().cx);
    k1.push_back(draw.distortion_k1_wide);
  }
  CHECK(spread(travel).sd == Approx(error.principal_point_travel_sd_px).epsilon(0.15));
  CHECK(std::abs(spread(focal).mean) < 4.0 * error.focal_error_sd / std::sqrt(3300.0));
  CHECK(spread(focal).sd == Approx(error.focal_error_sd).epsilon(0.1));
  CHECK(spread(centre_wide).sd == Approx(error.principal_point_error_sd_px).epsilon(0.15));
  CHECK(spread(centre_long).sd == Approx(10.0 * error.principal_point_error_sd_px).epsilon(0.15));
  CHECK(spread(k1).mean == Approx(error.distortion_k1_wide).margin(4.0 * error.distortion_k1_sd / std::sqrt(300.0)));

  const auto ideal = as::sim::draw_lens(lens, as::sim::LensCalibrationError::ideal(), rng);
  for (std::size_t row = 0; row < lens.table().size(); ++row) {
    CHECK(ideal.truth.table()[row].cx == lens.table()[row].cx);
    CHECK(ideal.calibration.table()[row].fx == lens.table()[row].fx);
  }
  CHECK(ideal.distortion_k1_wide == 0.0);
}

TEST_CASE("calibration error: the devices report the nominal head and lenses, the renderer the drawn ones") {
  as::sim::WorldParameters p;
  p.robot.encoder_noise_rad = 0.0;
  as::sim::SimRobot robot(p);
  auto& world = robot.world();
  CHECK(robot.head().geometry().baseline_m() == p.robot.baseline_m);
  CHECK(robot.head().geometry().mount(Side::left).matrix() == Eigen::Matrix4d::Identity());
  const auto t = world.truth();
  const auto nominal = world.head_model().cameras(t.joints, t.cameras[0].intrinsics, t.cameras[1].intrinsics);
  // The true left camera looks elsewhere than the nominal one (toe-in 0.15 deg and the spreads).
  const double angle = Eigen::AngleAxisd(nominal.left.head_from_camera.linear().transpose() *
                                         t.cameras[0].head_from_camera.linear()).angle();
  CHECK(angle > as::core::deg_to_rad(0.01));
  CHECK(angle < as::core::deg_to_rad(1.0));
  // The encoders read the true angles plus their offsets; a command reaches the reading.
  world.command_head({0.1, -0.05, 0.05}, {});
  for (int i = 0; i < 40; ++i) world.step();
  const auto reading = world.head_reading().joints;
  CHECK(reading.vergence_left_rad == Approx(-0.05).margin(1e-12));
  CHECK(std::abs(world.truth().joints.vergence_left_rad - reading.vergence_left_rad) > 1e-6);
  // The lens calibration the devices report differs from the truth by the calibration error.
  as::hw::LensState lens;
  REQUIRE(robot.left_lens().read_state(lens, as::hw::ReadingTime::latest(), std::chrono::milliseconds(10)) ==
          as::hw::DeviceStatus::ok);
  CHECK(lens.intrinsics.fx != world.truth().focal_px[0]);
  CHECK(lens.intrinsics.fx == Approx(world.truth().focal_px[0]).epsilon(0.03));
  // The distortion is the lens' at the wide end and falls to none at full zoom.
  CHECK(world.truth().distortion_k1[0] > 0.0);
  world.command_lens(Side::left, 1000.0);
  for (int i = 0; i < 100; ++i) world.step();
  CHECK(world.truth().distortion_k1[0] == 0.0);

  p.head_error = as::sim::HeadCalibrationError::ideal();
  p.lens_error = as::sim::LensCalibrationError::ideal();
  as::sim::World ideal(p);
  const auto ti = ideal.truth();
  CHECK(ti.cameras[0].head_from_camera.matrix() == ideal.head_model().head_from_camera(Side::left, ti.joints).matrix());
  CHECK(ti.focal_px[1] == ideal.lens_model(Side::right).intrinsics(0.0).fx);
}

TEST_CASE("calibration error: the distance is overestimated, the more the farther (Fig. 8)", "[slow]") {
  const std::vector<double> distances = {1.0, 2.0, 3.0, 4.0};
  std::vector<Spread> errors;
  int positive = 0, runs = 0;
  for (const double d : distances) {
    std::vector<double> e;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      as::sim::WorldParameters p;
      p.seed = seed;
      e.push_back(distance_error(p, d));
      positive += e.back() > 0.0;
      ++runs;
    }
    errors.push_back(spread(e));
    std::printf("distance %.1f m: error %+.1f mm mean, %.1f mm sd (12 seeds)\n", d, 1000.0 * errors.back().mean,
                1000.0 * errors.back().sd);
  }
  // Toe-in 2 x 0.15 deg against sd 0.13 deg of the disparity's other errors: a run underestimates
  // with probability about 1 %; the error grows about as distance^2 / baseline.
  CHECK(positive >= runs - 2);
  for (std::size_t i = 1; i < errors.size(); ++i) CHECK(errors[i].mean > errors[i - 1].mean);
  CHECK(errors.back().mean > 0.1);

  // The ideal head and lenses triangulate the distance exactly (no image noise here).
  as::sim::WorldParameters ideal;
  ideal.head_error = as::sim::HeadCalibrationError::ideal();
  ideal.lens_error = as::sim::LensCalibrationError::ideal();
  CHECK(std::abs(distance_error(ideal, 3.0)) < 1e-6);
  // Without the toe-in the sign is left to the spreads: both signs occur.
  int below = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    as::sim::WorldParameters p;
    p.seed = seed;
    p.head_error.vergence_toe_in_rad = 0.0;
    below += distance_error(p, 3.0) < 0.0;
  }
  CHECK(below > 0);
  CHECK(below < 12);
}

namespace test_calibration_error {

TEST_CASE("calibration error: the table's distortion is the true lens' within 0.005 px over the image") {
  // The true lens bends rays as WorldCamera::pixel; the table carries the plumb_bob coefficients
  // a chessboard calibration would fit (least squares over the image), in its own normalised
  // coordinates (its focal error included). Mapped by the table, a point lands where the truth
  // puts it but for the calibration's focal and principal point errors: with those removed,
  // within the fit's residual (measured 0.0016 px at k1 = 0.05; a third-order series inverse
  // was 0.076 px off).
  as::sim::LensCalibrationError error;
  error.distortion_k1_wide = 0.05;  // the strongest the default draw gives at 2.5 sd above its mean
  error.principal_point_error_sd_px = 0.0;
  const auto lens = as::geometry::ZoomLensModel<double>::parametric({500, 500, 319.5, 239.5, 640, 480}, 10.0);
  std::mt19937_64 rng(11);
  const auto draw = as::sim::draw_lens(lens, error, rng);
  double worst = 0.0;
  for (const double position : {0.0, 100.0, 450.0, 1000.0}) {
    const auto truth = draw.truth.intrinsics(position);
    const double t = position / 1000.0;
    const as::sim::WorldCamera camera{Eigen::Isometry3d::Identity(), truth, draw.distortion_k1_wide * (1.0 - t)};
    // The calibration's intrinsics with the truth's focal lengths and principal point: only its
    // distortion differs, scaled into its own units by its focal error.
    const auto calibrated = draw.calibration.intrinsics(position);
    const auto distortion = draw.calibration.distortion(position);
    for (int v = 0; v < 480; v += 30) {
      for (int u = 0; u < 640; u += 40) {
        // The ray the truth sends to (u, v), through the calibration's model: K_c x_c with
        // x_c the ray in the calibration's normalised units.
        const double xd = (u - truth.cx) / truth.fx, yd = (v - truth.cy) / truth.fy;
        const double r2 = xd * xd + yd * yd, k1 = draw.distortion_k1_wide * (1.0 - t);
        const Eigen::Vector3d ray(xd * (1.0 + k1 * r2), yd * (1.0 + k1 * r2), 1.0);
        REQUIRE((camera.pixel(ray) - Eigen::Vector2d(u, v)).norm() < 1e-9);
        const double scale = truth.fx / calibrated.fx;
        const Eigen::Vector2d modelled =
            distortion.distort(Eigen::Vector2d(scale * ray.x(), scale * ray.y())) / scale;
        const Eigen::Vector2d pixel(truth.fx * modelled.x() + truth.cx, truth.fy * modelled.y() + truth.cy);
        worst = std::max(worst, (pixel - Eigen::Vector2d(u, v)).norm());
      }
    }
  }
  INFO("largest distance from the true pixel " << worst << " px");
  CHECK(worst < 0.005);
  CHECK(worst > 0.0);
  CHECK(draw.calibration.has_distortion());
  CHECK_FALSE(as::sim::draw_lens(lens, as::sim::LensCalibrationError::ideal(), rng).calibration.has_distortion());
}

}  // namespace test_calibration_error
