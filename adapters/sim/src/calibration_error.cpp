#include "activesense/sim/calibration_error.hpp"

#include <cmath>
#include <vector>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

void require_sd(const char* name, double value) {
  core::require(std::isfinite(value) && value >= 0.0, name, value, "must be finite and non-negative");
}

}  // namespace

void HeadCalibrationError::validate() const {
  core::require(std::isfinite(vergence_toe_in_rad) && std::abs(vergence_toe_in_rad) < core::deg_to_rad(5.0),
                "vergence_toe_in_rad", vergence_toe_in_rad, "must be finite and below 5 degrees");
  require_sd("vergence_offset_sd_rad", vergence_offset_sd_rad);
  require_sd("tilt_offset_sd_rad", tilt_offset_sd_rad);
  require_sd("optical_centre_offset_sd_m", optical_centre_offset_sd_m);
  require_sd("baseline_error_sd_m", baseline_error_sd_m);
  require_sd("encoder_offset_sd_rad", encoder_offset_sd_rad);
}

void LensCalibrationError::validate() const {
  require_sd("principal_point_travel_sd_px", principal_point_travel_sd_px);
  core::require(std::isfinite(focal_error_sd) && focal_error_sd >= 0.0 && focal_error_sd < 0.05, "focal_error_sd",
                focal_error_sd, "must be in [0, 0.05)");
  require_sd("principal_point_error_sd_px", principal_point_error_sd_px);
  core::require(std::isfinite(distortion_k1_wide) && std::abs(distortion_k1_wide) < 0.5, "distortion_k1_wide",
                distortion_k1_wide, "must be finite and within +-0.5");
  core::require(std::isfinite(distortion_k1_sd) && distortion_k1_sd >= 0.0 && distortion_k1_sd < 0.1,
                "distortion_k1_sd", distortion_k1_sd, "must be in [0, 0.1)");
}

TrueHead draw_true_head(const geometry::StereoHead<double>& nominal, const HeadCalibrationError& error,
                        std::mt19937_64& rng) {
  error.validate();
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto mount = [&](double toward_other) {
    // On the vergence link (x forward, y left, z up): turned about z, pitched about y, and the
    // optical centre moved in x and y.
    const double yaw = toward_other * (error.vergence_toe_in_rad + error.vergence_offset_sd_rad * unit(rng));
    const double pitch = error.tilt_offset_sd_rad * unit(rng);
    const double dx = error.optical_centre_offset_sd_m * unit(rng);
    const double dy = error.optical_centre_offset_sd_m * unit(rng);
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    m.translation() = Eigen::Vector3d(dx, dy, 0.0);
    return m;
  };
  // Toward the other camera: clockwise seen from above for the left camera (at +y), negative.
  const Eigen::Isometry3d left = mount(-1.0), right = mount(1.0);
  const double baseline = nominal.baseline_m() + error.baseline_error_sd_m * unit(rng);
  geometry::HeadJointState<double> offset;
  offset.tilt_rad = error.encoder_offset_sd_rad * unit(rng);
  offset.vergence_left_rad = error.encoder_offset_sd_rad * unit(rng);
  offset.vergence_right_rad = error.encoder_offset_sd_rad * unit(rng);
  return {geometry::StereoHead<double>(baseline, nominal.limits(), left, right), offset};
}

LensDraw draw_lens(const geometry::ZoomLensModel<double>& design, const LensCalibrationError& error,
                   std::mt19937_64& rng) {
  error.validate();
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto rows = design.table();
  const double travel_x = error.principal_point_travel_sd_px * unit(rng);
  const double travel_y = error.principal_point_travel_sd_px * unit(rng);
  const double k1 = error.distortion_k1_wide + error.distortion_k1_sd * unit(rng);
  const double first = rows.front().motor_position, span = rows.back().motor_position - first;
  std::vector<geometry::ZoomCalibrationPoint<double>> truth = rows, calibration = rows;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = (rows[i].motor_position - first) / span;
    truth[i].cx += travel_x * t;
    truth[i].cy += travel_y * t;
    // The calibration measured the truth with an error per row.
    const double scale = 1.0 + error.focal_error_sd * unit(rng);
    const double pp_sd = error.principal_point_error_sd_px * truth[i].fx / rows.front().fx;
    calibration[i].fx = truth[i].fx / scale;
    calibration[i].fy = truth[i].fy / scale;
    calibration[i].cx = truth[i].cx + pp_sd * unit(rng);
    calibration[i].cy = truth[i].cy + pp_sd * unit(rng);
  }
  return {geometry::ZoomLensModel<double>(truth, design.width(), design.height()),
          geometry::ZoomLensModel<double>(calibration, design.width(), design.height()), k1};
}

}  // namespace activesense::sim
