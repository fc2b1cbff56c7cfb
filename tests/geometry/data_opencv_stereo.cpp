// Real data: the 13 chessboard stereo pairs of ../shared/data/opencv-stereo (OpenCV samples,
// 9x6 inner corners). Calibrated here with OpenCV, then triangulated and reprojected with the
// library's general stereo model. Registered only when the data is found.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_cameras.hpp"
#include "activesense/geometry/triangulation.hpp"

namespace {

const cv::Size board(9, 6);

struct Views {
  std::vector<std::vector<cv::Point2f>> left, right;
  std::vector<std::vector<cv::Point3f>> object;
  cv::Size image_size;
};

Views detect_corners() {
  Views views;
  const std::string dir = std::string(ACTIVESENSE_DATA_DIR) + "/opencv-stereo/";
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d.jpg", i);
    const cv::Mat l = cv::imread(dir + "left" + name, cv::IMREAD_GRAYSCALE);
    const cv::Mat r = cv::imread(dir + "right" + name, cv::IMREAD_GRAYSCALE);
    REQUIRE(!l.empty());
    REQUIRE(!r.empty());
    views.image_size = l.size();
    std::vector<cv::Point2f> cl, cr;
    REQUIRE(cv::findChessboardCorners(l, board, cl));
    REQUIRE(cv::findChessboardCorners(r, board, cr));
    const cv::TermCriteria criteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4);
    cv::cornerSubPix(l, cl, cv::Size(11, 11), cv::Size(-1, -1), criteria);
    cv::cornerSubPix(r, cr, cv::Size(11, 11), cv::Size(-1, -1), criteria);
    views.left.push_back(cl);
    views.right.push_back(cr);
    std::vector<cv::Point3f> object;
    for (int y = 0; y < board.height; ++y)
      for (int x = 0; x < board.width; ++x) object.emplace_back(float(x), float(y), 0.0f);
    views.object.push_back(object);
  }
  return views;
}

activesense::geometry::PinholeIntrinsicsd intrinsics(const cv::Mat& k, cv::Size size) {
  return {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2), size.width, size.height};
}

}  // namespace

TEST_CASE("opencv-stereo: corners triangulate one square apart, projection matches OpenCV", "[geometry][data]") {
  const Views views = detect_corners();
  REQUIRE(views.left.size() == 13);
  cv::Mat k1, d1, k2, d2, r, t, e, f;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::calibrateCamera(views.object, views.left, views.image_size, k1, d1, rvecs, tvecs);
  cv::calibrateCamera(views.object, views.right, views.image_size, k2, d2, rvecs, tvecs);
  const double rms = cv::stereoCalibrate(views.object, views.left, views.right, k1, d1, k2, d2, views.image_size, r,
                                         t, e, f, cv::CALIB_FIX_INTRINSIC);
  INFO("stereo calibration RMS " << rms << " px");
  REQUIRE(rms < 1.0);

  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int i = 0; i < 3; ++i) {
    translation(i) = t.at<double>(i);
    for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
  }
  const auto cameras = activesense::geometry::stereo_from_calibration(rotation, translation,
                                                                      intrinsics(k1, views.image_size),
                                                                      intrinsics(k2, views.image_size));
  cv::Mat rvec_right;
  cv::Rodrigues(r, rvec_right);

  std::vector<double> spacing;
  double worst_projection_difference = 0.0;
  for (std::size_t view = 0; view < views.left.size(); ++view) {
    // The library's model is a pinhole: remove the lens distortion first (to ideal pixels).
    std::vector<cv::Point2f> ul, ur;
    cv::undistortPoints(views.left[view], ul, k1, d1, cv::noArray(), k1);
    cv::undistortPoints(views.right[view], ur, k2, d2, cv::noArray(), k2);
    std::vector<Eigen::Vector3d> points;
    std::vector<cv::Point3d> cv_points;
    for (std::size_t c = 0; c < ul.size(); ++c) {
      const auto tri = activesense::geometry::triangulate(cameras, Eigen::Vector2d(ul[c].x, ul[c].y),
                                                          Eigen::Vector2d(ur[c].x, ur[c].y));
      REQUIRE(tri.ok());
      points.push_back(tri.point);
      cv_points.emplace_back(tri.point.x(), tri.point.y(), tri.point.z());
    }
    for (int y = 0; y < board.height; ++y) {
      for (int x = 0; x < board.width; ++x) {
        const int i = y * board.width + x;
        if (x + 1 < board.width) spacing.push_back((points[i + 1] - points[i]).norm());
        if (y + 1 < board.height) spacing.push_back((points[i + board.width] - points[i]).norm());
      }
    }
    // The library's projection against cv::projectPoints (no distortion: both are pinholes).
    std::vector<cv::Point2d> cv_left, cv_right;
    cv::projectPoints(cv_points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k1, cv::noArray(), cv_left);
    cv::projectPoints(cv_points, rvec_right, t, k2, cv::noArray(), cv_right);
    for (std::size_t c = 0; c < points.size(); ++c) {
      const auto p = activesense::geometry::project(cameras, points[c]);
      REQUIRE(p.ok());
      worst_projection_difference = std::max({worst_projection_difference, std::abs(p.pixels(0) - cv_left[c].x),
                                              std::abs(p.pixels(1) - cv_left[c].y),
                                              std::abs(p.pixels(2) - cv_right[c].x),
                                              std::abs(p.pixels(3) - cv_right[c].y)});
    }
  }
  double mean = 0.0;
  for (double s : spacing) mean += s;
  mean /= double(spacing.size());
  double variance = 0.0;
  for (double s : spacing) variance += (s - mean) * (s - mean);
  const double sd = std::sqrt(variance / double(spacing.size() - 1));
  INFO("neighbour spacing: mean " << mean << " squares, sd " << sd << " (" << spacing.size() << " pairs)");
  CHECK(mean == Approx(1.0).margin(0.01));
  CHECK(sd / mean < 0.02);
  INFO("worst |library - cv::projectPoints| " << worst_projection_difference << " px");
  CHECK(worst_projection_difference < 1e-6);
}
