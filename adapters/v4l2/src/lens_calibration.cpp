#include "activesense/v4l2/lens_calibration.hpp"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/core/check.hpp"

namespace activesense::v4l2 {

bool find_chessboard(const cv::Mat& grey, const Chessboard& board, std::vector<cv::Point2f>& corners) {
  if (grey.empty() || grey.type() != CV_8UC1) return false;
  corners.clear();
  if (!cv::findChessboardCorners(grey, board.inner_corners, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return false;
  }
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
  return corners.size() == std::size_t(board.inner_corners.area());
}

ZoomSettingCalibration calibrate_zoom_setting(double motor_position, const std::vector<cv::Mat>& views,
                                              const Chessboard& board) {
  core::require(board.inner_corners.width >= 2 && board.inner_corners.height >= 2, "inner_corners",
                board.inner_corners.area(), "must be at least 2 x 2");
  core::require_positive("square_m", board.square_m);
  ZoomSettingCalibration result;
  result.motor_position = motor_position;
  result.views_given = int(views.size());
  std::vector<cv::Point3f> model;
  for (int r = 0; r < board.inner_corners.height; ++r) {
    for (int c = 0; c < board.inner_corners.width; ++c) {
      model.emplace_back(float(c * board.square_m), float(r * board.square_m), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const cv::Mat& view : views) {
    core::require(!view.empty(), "view", 0, "must not be empty");
    if (size.area() == 0) size = view.size();
    core::require(view.size() == size, "view size", view.cols, "must be the same for all views of a setting");
    cv::Mat grey;
    if (view.channels() == 3) {
      cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = view;
    }
    std::vector<cv::Point2f> corners;
    if (!find_chessboard(grey, board, corners)) continue;
    object_points.push_back(model);
    image_points.push_back(corners);
  }
  result.views_used = int(image_points.size());
  core::require(result.views_used >= 3, "views showing the whole board", result.views_used, "must be at least 3");
  cv::Mat camera, distortion;
  std::vector<cv::Mat> rotations, translations;
  result.rms_px = cv::calibrateCamera(object_points, image_points, size, camera, distortion, rotations, translations,
                                      cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3);
  result.intrinsics = {camera.at<double>(0, 0), camera.at<double>(1, 1), camera.at<double>(0, 2),
                       camera.at<double>(1, 2), size.width, size.height};
  result.distortion = {distortion.at<double>(0), distortion.at<double>(1), distortion.at<double>(2),
                       distortion.at<double>(3), distortion.at<double>(4)};
  return result;
}

geometry::ZoomLensModel<double> zoom_lens_model(std::vector<ZoomSettingCalibration> settings, double sigma_px) {
  core::require(settings.size() >= 2, "zoom settings", settings.size(), "must be at least 2");
  std::sort(settings.begin(), settings.end(),
            [](const auto& a, const auto& b) { return a.motor_position < b.motor_position; });
  std::vector<geometry::ZoomCalibrationPoint<double>> rows;
  for (const auto& s : settings) {
    core::require(s.intrinsics.width == settings.front().intrinsics.width &&
                      s.intrinsics.height == settings.front().intrinsics.height,
                  "image size", s.intrinsics.width, "must be the same at every zoom setting");
    rows.push_back(
        {s.motor_position, s.intrinsics.fx, s.intrinsics.fy, s.intrinsics.cx, s.intrinsics.cy, sigma_px, s.distortion});
  }
  return geometry::ZoomLensModel<double>(rows, settings.front().intrinsics.width, settings.front().intrinsics.height);
}

}  // namespace activesense::v4l2
