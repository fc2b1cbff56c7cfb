#pragma once
/// \file
/// The stereo measurement model of the paper's filter (section 2.1): the observation o_t =
/// (uL, vL, uR, vR), the image positions of the target in both cameras, as a function of the
/// 9-D state and of the head's joint angles and the intrinsics in force at capture; its 4x9
/// Jacobian; and the one-camera (2-D) variants for frames where only one tracker sees the
/// target.

#include <Eigen/Core>

#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/geometry/projection.hpp"

namespace activesense::estimation {

/// h(q) and H = dh/dq of an M-dimensional image measurement (M = 4 stereo, 2 one camera).
template <typename Scalar, int M>
struct ImageMeasurement {
  Eigen::Matrix<Scalar, M, 1> predicted = Eigen::Matrix<Scalar, M, 1>::Zero();
  Eigen::Matrix<Scalar, M, 9> jacobian = Eigen::Matrix<Scalar, M, 9>::Zero();
  geometry::ProjectionStatus status = geometry::ProjectionStatus::not_finite;

  bool ok() const { return status == geometry::ProjectionStatus::ok; }
};

namespace detail {

// h and H of the 9-state filter from a projection of its position: H = [d pixels / d position, 0].
template <typename Scalar, int M>
ImageMeasurement<Scalar, M> from_projection(const Eigen::Matrix<Scalar, M, 1>& pixels,
                                            const Eigen::Matrix<Scalar, M, 3>& jacobian,
                                            geometry::ProjectionStatus status) {
  ImageMeasurement<Scalar, M> m;
  m.predicted = pixels;
  m.jacobian.template leftCols<3>() = jacobian;
  m.status = status;
  return m;
}

template <typename Scalar, int M>
UpdateResult<Scalar> update_with(TargetFilter<Scalar>& filter, const ImageMeasurement<Scalar, M>& m,
                                 const Eigen::Matrix<Scalar, M, 1>& z, const Eigen::Matrix<Scalar, M, M>& r,
                                 Scalar gate_chi2) {
  if (!m.ok()) return {};
  // The measurement depends on the position only: pass H's three leading columns.
  return filter.update(z, m.predicted, Eigen::Matrix<Scalar, M, 3>(m.jacobian.template leftCols<3>()), r, gate_chi2);
}

}  // namespace detail

/// Both cameras: (uL, vL, uR, vR) and its 4x9 Jacobian (zero in velocity and acceleration).
template <typename Scalar>
ImageMeasurement<Scalar, 4> stereo_measurement(const geometry::StereoCameras<Scalar>& cameras,
                                               const Eigen::Matrix<Scalar, 9, 1>& state) {
  const auto p = geometry::project(cameras, Eigen::Matrix<Scalar, 3, 1>(state.template head<3>()));
  return detail::from_projection<Scalar, 4>(p.pixels, p.jacobian, p.status);
}

/// One camera: (u, v) and its 2x9 Jacobian.
template <typename Scalar>
ImageMeasurement<Scalar, 2> mono_measurement(const geometry::CameraView<Scalar>& camera,
                                             const Eigen::Matrix<Scalar, 9, 1>& state) {
  const auto p = geometry::project(camera, Eigen::Matrix<Scalar, 3, 1>(state.template head<3>()));
  return detail::from_projection<Scalar, 2>(p.pixel, p.jacobian, p.status);
}

/// R of a stereo measurement: independent pixel noise, sigma_left_px on (uL, vL) and
/// sigma_right_px on (uR, vR).
template <typename Scalar>
Eigen::Matrix<Scalar, 4, 4> stereo_noise(Scalar sigma_left_px, Scalar sigma_right_px) {
  Eigen::Matrix<Scalar, 4, 1> variances;
  variances << sigma_left_px * sigma_left_px, sigma_left_px * sigma_left_px, sigma_right_px * sigma_right_px,
      sigma_right_px * sigma_right_px;
  return variances.asDiagonal();
}

/// Updates the 9-state filter with both cameras' pixels z = (uL, vL, uR, vR). A state that
/// projects behind a camera is reported as invalid input, the filter untouched.
template <typename Scalar>
UpdateResult<Scalar> update_stereo(TargetFilter<Scalar>& filter, const geometry::StereoCameras<Scalar>& cameras,
                                   const Eigen::Matrix<Scalar, 4, 1>& z, const Eigen::Matrix<Scalar, 4, 4>& r,
                                   Scalar gate_chi2 = Scalar(0)) {
  return detail::update_with(filter, stereo_measurement(cameras, filter.state()), z, r, gate_chi2);
}

/// Updates the 9-state filter with one camera's pixel z = (u, v); likewise.
template <typename Scalar>
UpdateResult<Scalar> update_mono(TargetFilter<Scalar>& filter, const geometry::CameraView<Scalar>& camera,
                                 const Eigen::Matrix<Scalar, 2, 1>& z, const Eigen::Matrix<Scalar, 2, 2>& r,
                                 Scalar gate_chi2 = Scalar(0)) {
  return detail::update_with(filter, mono_measurement(camera, filter.state()), z, r, gate_chi2);
}

}  // namespace activesense::estimation
