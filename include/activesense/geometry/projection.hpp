#pragma once
/// \file
/// Projection of a 3-D point of the head frame into one or both cameras, with the analytic
/// Jacobian with respect to the point: the observation function h(q) of the paper's extended
/// Kalman filter (section 2.1) and its linearisation H.

#include <cmath>

#include <Eigen/Core>

#include "activesense/geometry/stereo_cameras.hpp"

namespace activesense::geometry {

/// Why a projection has no pixel.
enum class ProjectionStatus {
  ok,
  behind_camera,  ///< depth in the optical frame at or below the minimum depth
  not_finite,     ///< the point, the pose or the intrinsics had a non-finite value
};

/// The pixel of one camera and d(u, v)/d(point in the head frame).
template <typename Scalar>
struct Projection {
  Eigen::Matrix<Scalar, 2, 1> pixel = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 3> jacobian = Eigen::Matrix<Scalar, 2, 3>::Zero();
  Scalar depth = Scalar(0);  ///< z of the point in the camera's optical frame, metres
  ProjectionStatus status = ProjectionStatus::not_finite;

  bool ok() const { return status == ProjectionStatus::ok; }
};

/// Both cameras' pixels (uL, vL, uR, vR), the paper's observation o_t, and its Jacobian.
template <typename Scalar>
struct StereoProjection {
  Eigen::Matrix<Scalar, 4, 1> pixels = Eigen::Matrix<Scalar, 4, 1>::Zero();
  Eigen::Matrix<Scalar, 4, 3> jacobian = Eigen::Matrix<Scalar, 4, 3>::Zero();
  ProjectionStatus status = ProjectionStatus::not_finite;  ///< the worse of the two cameras

  bool ok() const { return status == ProjectionStatus::ok; }
};

/// Projects a head-frame point into one camera: X_c = R^T (X - t), u = fx x/z + cx,
/// v = fy y/z + cy, with d(u, v)/dX = [[fx/z, 0, -fx x/z^2], [0, fy/z, -fy y/z^2]] R^T.
/// Points closer than `min_depth_m` in front of the camera are `behind_camera`.
template <typename Scalar>
Projection<Scalar> project(const CameraView<Scalar>& camera, const Eigen::Matrix<Scalar, 3, 1>& point,
                           Scalar min_depth_m = Scalar(1e-3)) {
  Projection<Scalar> result;
  const auto& k = camera.intrinsics;
  const Eigen::Matrix<Scalar, 3, 3> rt = camera.head_from_camera.linear().transpose();
  const Eigen::Matrix<Scalar, 3, 1> xc = rt * (point - camera.head_from_camera.translation());
  if (!xc.allFinite() || !std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy)) {
    return result;
  }
  result.depth = xc.z();
  if (xc.z() <= min_depth_m) {
    result.status = ProjectionStatus::behind_camera;
    return result;
  }
  const Scalar inv_z = Scalar(1) / xc.z();
  const Scalar xn = xc.x() * inv_z;
  const Scalar yn = xc.y() * inv_z;
  result.pixel << k.fx * xn + k.cx, k.fy * yn + k.cy;
  Eigen::Matrix<Scalar, 2, 3> d_pixel_d_xc;
  d_pixel_d_xc << k.fx * inv_z, Scalar(0), -k.fx * xn * inv_z, Scalar(0), k.fy * inv_z,
      -k.fy * yn * inv_z;
  result.jacobian = d_pixel_d_xc * rt;
  result.status = ProjectionStatus::ok;
  return result;
}

/// Projects a head-frame point into both cameras: (uL, vL, uR, vR) and the 4x3 Jacobian.
template <typename Scalar>
StereoProjection<Scalar> project(const StereoCameras<Scalar>& cameras,
                                 const Eigen::Matrix<Scalar, 3, 1>& point,
                                 Scalar min_depth_m = Scalar(1e-3)) {
  const Projection<Scalar> left = project(cameras.left, point, min_depth_m);
  const Projection<Scalar> right = project(cameras.right, point, min_depth_m);
  StereoProjection<Scalar> result;
  result.pixels << left.pixel, right.pixel;
  result.jacobian << left.jacobian, right.jacobian;
  if (left.status == ProjectionStatus::not_finite || right.status == ProjectionStatus::not_finite) {
    result.status = ProjectionStatus::not_finite;
  } else if (!left.ok() || !right.ok()) {
    result.status = ProjectionStatus::behind_camera;
  } else {
    result.status = ProjectionStatus::ok;
  }
  return result;
}

}  // namespace activesense::geometry
