#pragma once
/// \file
/// How the simulated robot's true head and lenses differ from the nominal models its calibration
/// gives the task (issue #19, items 1 and 2). The renderer uses the true head and lenses; the
/// devices report the nominal ones, as a real robot's calibration would. Every error is drawn
/// once per run from the world's seed. docs/sim.md says where the magnitudes come from and why
/// the default vergence error makes the distance estimate too long, as in the paper's Fig. 8.

#include <array>
#include <random>

#include "activesense/core/angles.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"

namespace activesense::sim {

/// The head's calibration error (section 2.1: "inaccuracies in the camera vergences").
/// Defaults: what a careful lab leaves after calibrating a verging head, see docs/sim.md.
struct HeadCalibrationError {
  /// Mean turn of each camera toward the other on its vergence link, the robot's systematic
  /// error (the same in every run). Positive (toe-in) makes the triangulated distance too long.
  double vergence_toe_in_rad = core::deg_to_rad(0.15);
  double vergence_offset_sd_rad = core::deg_to_rad(0.05);  ///< per camera and run, about the toe-in
  double tilt_offset_sd_rad = core::deg_to_rad(0.10);      ///< per camera and run: pitch on its link
  double optical_centre_offset_sd_m = 0.002;  ///< per camera and run, forward and sideways off the vergence axis
  double baseline_error_sd_m = 0.001;         ///< per run: true baseline minus the nominal one
  double encoder_offset_sd_rad = core::deg_to_rad(0.05);  ///< per joint and run: reading minus true angle

  /// No error: the true head is the nominal one.
  static HeadCalibrationError ideal() { return {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }
  void validate() const;
};

/// The zoom lenses' deviation from ideal pinhole lenses, and the calibration table's error.
struct LensCalibrationError {
  /// Per lens and run: how far (sd, x and y each) the true principal point travels between the
  /// widest and the longest focal length, linearly in the motor position.
  double principal_point_travel_sd_px = 6.0;
  /// Per calibration row: true focal length = the table's x (1 + e), e ~ N(0, sd).
  double focal_error_sd = 0.005;
  /// Per calibration row: the table's principal point error (x and y), in pixels at the wide
  /// end and growing with the focal length (a constant angle, 0.06 deg at the default).
  double principal_point_error_sd_px = 0.5;
  /// Radial distortion of the true lens: the viewing ray of the normalised image point x is
  /// x (1 + k1 |x|^2); k1 = mean + N(0, sd) per lens at the wide end, falling linearly with the
  /// motor position to 0 at the longest focal length. Positive is barrel distortion (about 8 px
  /// in the corners of 640 x 480 at 500 px). The calibration table carries it as the plumb_bob
  /// coefficients a chessboard calibration would fit (draw_lens()), with the row's focal error.
  double distortion_k1_wide = 0.03;
  double distortion_k1_sd = 0.01;

  /// No error: the true lenses are the table's, without distortion.
  static LensCalibrationError ideal() { return {0.0, 0.0, 0.0, 0.0, 0.0}; }
  void validate() const;
};

/// One run's draw of the true head: the nominal head with the errors, and the encoders' zeros.
struct TrueHead {
  geometry::StereoHead<double> head;
  geometry::HeadJointState<double> encoder_offset_rad;  ///< reading = true angle + offset
};

/// Draws the true head for a run around `nominal`.
TrueHead draw_true_head(const geometry::StereoHead<double>& nominal, const HeadCalibrationError& error,
                        std::mt19937_64& rng);

/// One lens of one run: the truth the renderer uses and the table its calibration gives.
struct LensDraw {
  geometry::ZoomLensModel<double> truth;
  geometry::ZoomLensModel<double> calibration;
  double distortion_k1_wide = 0.0;  ///< k1 at the widest setting, 0 at the longest
};

/// Draws one lens around the ideal lens `design` (its table's rows are the calibration's).
LensDraw draw_lens(const geometry::ZoomLensModel<double>& design, const LensCalibrationError& error,
                   std::mt19937_64& rng);

}  // namespace activesense::sim
