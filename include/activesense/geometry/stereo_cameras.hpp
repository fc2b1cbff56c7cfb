#pragma once
/// \file
/// Two calibrated cameras in a common frame: where each camera is and what intrinsics it has
/// at one instant. The verging head (stereo_head.hpp) produces one for every joint state; a
/// fixed rig calibrated with OpenCV produces one with stereo_from_calibration().

#include <Eigen/Geometry>

#include "activesense/core/check.hpp"
#include "activesense/geometry/intrinsics.hpp"

namespace activesense::geometry {

/// Which camera of the stereo pair.
enum class Side { left, right };

/// One camera at one instant: the pose of its optical frame (z forward, x right, y down) in the
/// head frame, and the intrinsics in force.
template <typename Scalar>
struct CameraView {
  Eigen::Transform<Scalar, 3, Eigen::Isometry> head_from_camera =
      Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
  PinholeIntrinsics<Scalar> intrinsics;

  /// The camera's optical centre in the head frame.
  Eigen::Matrix<Scalar, 3, 1> centre() const { return head_from_camera.translation(); }

  /// The unit direction, in the head frame, of the viewing ray through pixel `px` (the inverse
  /// of the pinhole projection up to depth).
  Eigen::Matrix<Scalar, 3, 1> viewing_ray(const Eigen::Matrix<Scalar, 2, 1>& px) const {
    const auto& k = intrinsics;
    const Eigen::Matrix<Scalar, 3, 1> normalised((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy, Scalar(1));
    return head_from_camera.linear() * normalised.normalized();
  }
};

/// Both cameras of a stereo pair at one instant, in one head frame.
template <typename Scalar>
struct StereoCameras {
  CameraView<Scalar> left;
  CameraView<Scalar> right;

  const CameraView<Scalar>& operator[](Side side) const { return side == Side::left ? left : right; }
};

/// The general stereo model from a stereo calibration in OpenCV's convention
/// (cv::stereoCalibrate): a point X in the left camera's frame is R X + T in the right one's.
/// The head frame of the result is the left camera's optical frame. Works for any calibrated
/// rig, verging or not. Throws core::InvalidArgument for a rotation that is not orthonormal, or
/// for non-finite or invalid inputs.
template <typename Scalar>
StereoCameras<Scalar> stereo_from_calibration(const Eigen::Matrix<Scalar, 3, 3>& rotation,
                                              const Eigen::Matrix<Scalar, 3, 1>& translation,
                                              const PinholeIntrinsics<Scalar>& left,
                                              const PinholeIntrinsics<Scalar>& right) {
  core::require_all_finite("rotation", rotation);
  core::require_all_finite("translation", translation);
  const Scalar orthonormality = (rotation * rotation.transpose() -
                                 Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff();
  core::require(orthonormality < Scalar(1e-4) && rotation.determinant() > Scalar(0), "rotation",
                orthonormality, "must be a proper rotation (max |R R^T - I|)");
  left.validate();
  right.validate();
  StereoCameras<Scalar> cameras;
  cameras.left.intrinsics = left;
  cameras.right.intrinsics = right;
  // head_from_right maps right-frame points into the left frame: X_l = R^T (X_r - T).
  cameras.right.head_from_camera.linear() = rotation.transpose();
  cameras.right.head_from_camera.translation() = -rotation.transpose() * translation;
  return cameras;
}

}  // namespace activesense::geometry
