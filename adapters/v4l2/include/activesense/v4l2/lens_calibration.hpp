#pragma once
/// \file
/// Calibrating a zoom lens (the table of geometry::ZoomLensModel): at each of several zoom
/// settings, views of a chessboard give the focal lengths, principal point and radial distortion
/// by OpenCV's calibrateCamera (Zhang's method); the settings together give the lens model whose
/// motor positions are the device's zoom units. examples/calibrate_zoom runs it on folders of images.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "activesense/geometry/zoom_lens.hpp"

namespace activesense::v4l2 {

/// The calibration target.
struct Chessboard {
  cv::Size inner_corners{9, 6};  ///< corners where four squares meet, columns x rows
  double square_m = 0.025;       ///< side of one square
};

/// The calibration of one zoom setting.
struct ZoomSettingCalibration {
  double motor_position = 0.0;
  geometry::PinholeIntrinsics<double> intrinsics;
  geometry::PlumbBobDistortion<double> distortion;  ///< k1, k2 (tangential terms and k3 fixed at 0)
  double rms_px = 0.0;       ///< reprojection error over all corners
  int views_used = 0;        ///< views in which the whole board was found
  int views_given = 0;
};

/// Finds the board's inner corners to sub-pixel accuracy in a grey view; false when not all of
/// them are visible.
bool find_chessboard(const cv::Mat& grey, const Chessboard& board, std::vector<cv::Point2f>& corners);

/// Calibrates one setting from its views (8-bit grey or BGR, all the same size). Throws
/// core::InvalidArgument for views of different sizes, an empty view, or fewer than 3 views
/// showing the whole board.
ZoomSettingCalibration calibrate_zoom_setting(double motor_position, const std::vector<cv::Mat>& views,
                                              const Chessboard& board);

/// The lens model from calibrated settings (sorted by motor position), with their distortion,
/// every row with pixel noise `sigma_px`. Throws core::InvalidArgument for fewer than 2 settings, settings of
/// different image sizes, or focal lengths that do not increase with motor position (a lens
/// that counts the other way: negate its positions).
geometry::ZoomLensModel<double> zoom_lens_model(std::vector<ZoomSettingCalibration> settings, double sigma_px = 0.5);

}  // namespace activesense::v4l2
