#pragma once
/// \file
/// Triangulation of a stereo pair of pixels to a head-frame point with its covariance: the
/// initial belief of the paper's Kalman filter (section 2.1) once both trackers have a target.

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "activesense/geometry/projection.hpp"

namespace activesense::geometry {

/// Why a triangulation has no point.
enum class TriangulationStatus {
  ok,
  not_finite,      ///< a pixel, a noise level or a camera had a non-finite value
  parallel_rays,   ///< the two viewing rays do not meet in front of both cameras
  behind_camera,   ///< the best point lies behind (or at) one of the cameras
  not_converged,   ///< the reprojection refinement did not settle, or its normal matrix is singular
};

/// A triangulated point: position in the head frame, its covariance from the pixel noise
/// (first-order), and the RMS reprojection error in pixels.
template <typename Scalar>
struct Triangulation {
  Eigen::Matrix<Scalar, 3, 1> point = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Eigen::Matrix<Scalar, 3, 3> covariance = Eigen::Matrix<Scalar, 3, 3>::Zero();
  Scalar rms_reprojection_px = Scalar(0);
  TriangulationStatus status = TriangulationStatus::not_finite;

  bool ok() const { return status == TriangulationStatus::ok; }
};

/// Triangulates pixels (uL, vL) and (uR, vR): the midpoint of the closest approach of the two
/// rays, refined by Gauss-Newton on the reprojection error weighted by the pixel noise. The
/// covariance is (J^T W J)^-1 at the solution, W = diag(1/sigma^2), the Cramer-Rao bound of the
/// linearised problem.
template <typename Scalar>
Triangulation<Scalar> triangulate(const StereoCameras<Scalar>& cameras,
                                  const Eigen::Matrix<Scalar, 2, 1>& left_px,
                                  const Eigen::Matrix<Scalar, 2, 1>& right_px,
                                  Scalar sigma_left_px = Scalar(1), Scalar sigma_right_px = Scalar(1)) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec4 = Eigen::Matrix<Scalar, 4, 1>;
  Triangulation<Scalar> result;
  if (!left_px.allFinite() || !right_px.allFinite() || !(sigma_left_px > Scalar(0)) ||
      !(sigma_right_px > Scalar(0)) || !std::isfinite(sigma_left_px) || !std::isfinite(sigma_right_px) ||
      !cameras.left.head_from_camera.matrix().allFinite() ||
      !cameras.right.head_from_camera.matrix().allFinite()) {
    return result;
  }
  const Vec3 c1 = cameras.left.centre(), c2 = cameras.right.centre();
  const Vec3 d1 = cameras.left.viewing_ray(left_px), d2 = cameras.right.viewing_ray(right_px);
  // Closest approach: minimise |c1 + l1 d1 - c2 - l2 d2| over l1, l2.
  const Scalar b = d1.dot(d2);
  const Vec3 w = c1 - c2;
  const Scalar denominator = Scalar(1) - b * b;
  if (!(denominator > Scalar(1e-12))) {
    result.status = TriangulationStatus::parallel_rays;
    return result;
  }
  const Scalar l1 = (b * d2.dot(w) - d1.dot(w)) / denominator;
  const Scalar l2 = (d2.dot(w) - b * d1.dot(w)) / denominator;
  if (!(l1 > Scalar(0)) || !(l2 > Scalar(0))) {
    result.status = TriangulationStatus::parallel_rays;
    return result;
  }
  Vec3 x = (c1 + l1 * d1 + c2 + l2 * d2) / Scalar(2);

  Vec4 measured;
  measured << left_px, right_px;
  Vec4 weight;
  const Scalar weight_left = Scalar(1) / (sigma_left_px * sigma_left_px);
  const Scalar weight_right = Scalar(1) / (sigma_right_px * sigma_right_px);
  weight << weight_left, weight_left, weight_right, weight_right;
  Eigen::Matrix<Scalar, 3, 3> normal;
  Vec4 residual;
  Scalar last_step = std::numeric_limits<Scalar>::infinity();
  for (int iteration = 0; iteration < 20; ++iteration) {
    const StereoProjection<Scalar> p = project(cameras, x);
    if (!p.ok()) {
      result.status = p.status == ProjectionStatus::not_finite ? TriangulationStatus::not_finite
                                                               : TriangulationStatus::behind_camera;
      return result;
    }
    residual = measured - p.pixels;
    const Eigen::Matrix<Scalar, 3, 4> jtw = p.jacobian.transpose() * weight.asDiagonal();
    normal = jtw * p.jacobian;
    const Eigen::LLT<Eigen::Matrix<Scalar, 3, 3>> llt(normal);
    if (llt.info() != Eigen::Success) break;
    const Vec3 step = llt.solve(jtw * residual);
    x += step;
    last_step = step.norm();
    if (last_step <= Scalar(16) * std::numeric_limits<Scalar>::epsilon() * x.norm()) break;
  }
  const StereoProjection<Scalar> final_projection = project(cameras, x);
  if (!final_projection.ok()) {
    result.status = TriangulationStatus::behind_camera;
    return result;
  }
  residual = measured - final_projection.pixels;
  normal = final_projection.jacobian.transpose() * weight.asDiagonal() * final_projection.jacobian;
  const Eigen::LLT<Eigen::Matrix<Scalar, 3, 3>> llt(normal);
  if (llt.info() != Eigen::Success) {
    result.status = TriangulationStatus::not_converged;
    return result;
  }
  result.point = x;
  result.covariance = llt.solve(Eigen::Matrix<Scalar, 3, 3>::Identity());
  result.covariance = (result.covariance + result.covariance.transpose()).eval() / Scalar(2);
  result.rms_reprojection_px = std::sqrt(residual.squaredNorm() / Scalar(4));
  // In float the steps may stall above the tight tolerance at a point that is already optimal:
  // accept a last step below sqrt(epsilon) of the range.
  const bool converged =
      last_step <= std::sqrt(std::numeric_limits<Scalar>::epsilon()) * std::fmax(Scalar(1), x.norm());
  result.status = converged ? TriangulationStatus::ok : TriangulationStatus::not_converged;
  return result;
}

}  // namespace activesense::geometry
