#include "activesense/sim/calibration_error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "activesense/core/check.hpp"

namespace activesense::sim {
namespace {

void require_sd(const char* name, double value) {
  core::require(std::isfinite(value) && value >= 0.0, name, value, "must be finite and non-negative");
}

// The radial plumb_bob distortion (k1 k2 k3) a chessboard calibration fits to the true lens
// x_u = x_d (1 + a |x_d|^2) over the image of `k` (its corners' radius), by least squares on the
// distorted radius against the undistorted one, weighted by the image area at each radius; in
// the calibration's own normalised units, which its focal error `scale` (true / calibrated
// focal length) stretches by that factor: k_n' = k_n / scale^(2n). Within 0.002 px of the truth
// over 640 x 480 at 500 px for a = 0.05 (tests/sim).
geometry::PlumbBobDistortion<double> fitted_distortion(double a, const geometry::ZoomCalibrationPoint<double>& k,
                                                       int width, int height, double scale) {
  if (a == 0.0) return {};
  double rd_max = 0.0;
  for (const double u : {-0.5, width - 0.5}) {
    for (const double v : {-0.5, height - 0.5}) {
      rd_max = std::max(rd_max, std::hypot((u - k.cx) / k.fx, (v - k.cy) / k.fy));
    }
  }
  // Samples over the distorted radius, each with its undistorted radius ru = rd (1 + a rd^2);
  // the fit: rd = ru (1 + k1 ru^2 + k2 ru^4 + k3 ru^6).
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  const int samples = 200;
  for (int j = 1; j <= samples; ++j) {
    const double rd = rd_max * j / samples, ru = rd * (1.0 + a * rd * rd), r2 = ru * ru;
    const Eigen::Vector3d row(ru * r2, ru * r2 * r2, ru * r2 * r2 * r2);
    normal += rd * row * row.transpose();
    right += rd * row * (rd - ru);
  }
  const Eigen::Vector3d c = normal.ldlt().solve(right);
  const double s2 = scale * scale;
  return {c[0] / s2, c[1] / (s2 * s2), 0.0, 0.0, c[2] / (s2 * s2 * s2)};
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
    // The distortion a chessboard calibration fits to the true lens: no draw of its own (the
    // world is the same either way).
    calibration[i].distortion = fitted_distortion(k1 * (1.0 - t), truth[i], design.width(), design.height(), scale);
  }
  return {geometry::ZoomLensModel<double>(truth, design.width(), design.height()),
          geometry::ZoomLensModel<double>(calibration, design.width(), design.height()), k1};
}

}  // namespace activesense::sim
