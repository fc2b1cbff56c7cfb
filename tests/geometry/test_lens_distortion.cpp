#include "activesense/geometry/lens_distortion.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/calib3d.hpp>

namespace as = activesense;
using as::geometry::PinholeIntrinsics;
using as::geometry::PlumbBobDistortion;

namespace {

// A wide zoom setting's lens as OpenCV's samples calibrate (barrel, k1 < 0) with tangential terms.
const PlumbBobDistortion<double> sample_barrel{-0.28, 0.09, 0.0012, -0.0007, -0.012};
const PinholeIntrinsics<double> sample_wide{532.8, 531.2, 342.5, 233.9, 640, 480};

std::vector<Eigen::Vector2d> image_grid(const PinholeIntrinsics<double>& k, int step) {
  std::vector<Eigen::Vector2d> pixels;
  for (int v = 0; v < k.height; v += step) {
    for (int u = 0; u < k.width; u += step) pixels.emplace_back(u, v);
  }
  pixels.emplace_back(k.width - 1, k.height - 1);
  return pixels;
}

cv::Mat camera_matrix(const PinholeIntrinsics<double>& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat coefficients(const PlumbBobDistortion<double>& d) {
  const auto c = d.coefficients();
  return (cv::Mat_<double>(1, 5) << c[0], c[1], c[2], c[3], c[4]);
}

}  // namespace

TEST_CASE("lens distortion: distort_pixel is cv::projectPoints over the image") {
  std::vector<cv::Point3d> rays;
  std::vector<Eigen::Vector2d> pinhole;
  for (const auto& px : image_grid(sample_wide, 40)) {
    pinhole.push_back(px);
    rays.emplace_back((px.x() - sample_wide.cx) / sample_wide.fx, (px.y() - sample_wide.cy) / sample_wide.fy, 1.0);
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), camera_matrix(sample_wide), coefficients(sample_barrel), projected);
  double worst = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector2d ours = sample_barrel.distort_pixel(sample_wide, pinhole[i]);
    worst = std::max(worst, (ours - Eigen::Vector2d(projected[i].x, projected[i].y)).lpNorm<Eigen::Infinity>());
  }
  CHECK(worst < 1e-9);  // the same polynomial, evaluated in another order
}

TEST_CASE("lens distortion: undistort_pixel inverts distort_pixel and agrees with cv::undistortPoints") {
  std::vector<cv::Point2d> raw;
  std::vector<Eigen::Vector2d> ours;
  double worst_round_trip = 0.0;
  for (const auto& px : image_grid(sample_wide, 20)) {
    const auto pinhole = sample_barrel.undistort_pixel(sample_wide, px);
    REQUIRE(pinhole);
    worst_round_trip = std::max(worst_round_trip, (sample_barrel.distort_pixel(sample_wide, *pinhole) - px).lpNorm<Eigen::Infinity>());
    raw.emplace_back(px.x(), px.y());
    ours.push_back(*pinhole);
  }
  // Newton's method stops at 1e-12 in normalised units: 5.3e-10 px at 532 px.
  CHECK(worst_round_trip < 1e-9);
  // OpenCV iterates a fixed point; with enough iterations it reaches the same points.
  std::vector<cv::Point2d> opencv;
  cv::undistortPoints(raw, opencv, camera_matrix(sample_wide), coefficients(sample_barrel), cv::noArray(), camera_matrix(sample_wide),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  double worst = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    worst = std::max(worst, (ours[i] - Eigen::Vector2d(opencv[i].x, opencv[i].y)).lpNorm<Eigen::Infinity>());
  }
  INFO("largest difference from cv::undistortPoints " << worst << " px");
  CHECK(worst < 1e-6);
}

TEST_CASE("lens distortion: the analytic Jacobian is the numeric one") {
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.31, -0.22), Eigen::Vector2d(-0.6, 0.45)}) {
    const Eigen::Matrix2d analytic = sample_barrel.distort_jacobian(x);
    Eigen::Matrix2d numeric;
    const double h = 1e-6;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step[c] = h;
      numeric.col(c) = (sample_barrel.distort(x + step) - sample_barrel.distort(x - step)) / (2.0 * h);
    }
    CHECK((analytic - numeric).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("lens distortion: none is the identity, bad points and folded models give nothing") {
  const PlumbBobDistortion<double> none;
  CHECK(none.is_zero());
  const Eigen::Vector2d px(12.25, 470.5);
  CHECK(none.distort_pixel(sample_wide, px) == px);
  CHECK(*none.undistort_pixel(sample_wide, px) == px);
  CHECK_FALSE(none.undistort_pixel(sample_wide, Eigen::Vector2d(std::nan(""), 3.0)));
  CHECK_FALSE(sample_barrel.undistort_pixel(sample_wide, Eigen::Vector2d(std::numeric_limits<double>::infinity(), 3.0)));
  // Strong sample_barrel distortion folds over beyond r = 1 / sqrt(3 |k1|): a raw point beyond the
  // fold's image has no undistorted point, and none is made up.
  const PlumbBobDistortion<double> folded{-0.5, 0.0, 0.0, 0.0, 0.0};
  CHECK_FALSE(folded.undistort(Eigen::Vector2d(0.6, 0.0)));  // the model reaches at most 0.544
  const auto inside = folded.undistort(Eigen::Vector2d(0.3, 0.1));
  REQUIRE(inside);
  CHECK((folded.distort(*inside) - Eigen::Vector2d(0.3, 0.1)).norm() < 1e-12);
  // camera_info's D, in its order.
  CHECK(sample_barrel.coefficients() ==
        std::array<double, 5>{sample_barrel.k1, sample_barrel.k2, sample_barrel.p1, sample_barrel.p2, sample_barrel.k3});
  CHECK_THROWS_AS((PlumbBobDistortion<double>{0.1, std::nan(""), 0, 0, 0}.validate()), as::core::InvalidArgument);
}
