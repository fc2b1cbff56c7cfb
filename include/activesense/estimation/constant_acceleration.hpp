#pragma once
/// \file
/// The paper's 9-D target state, 3-D position, velocity and acceleration (section 2.1), with
/// the exact discretisation of the white-jerk (continuous Wiener-process acceleration) model,
/// and a state transform for known ego-motion of the head frame.
///
/// Per axis, for time step dt and jerk power spectral density q (m^2/s^5):
///   F = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]],
///   Q = q [[dt^5/20, dt^4/8, dt^3/6], [dt^4/8, dt^3/3, dt^2/2], [dt^3/6, dt^2/2, dt]].
/// The 9-D state is ordered [p_x p_y p_z v_x v_y v_z a_x a_y a_z]: F_9 = F (x) I_3,
/// Q_9 = Q (x) I_3.

#include <cmath>

#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/estimation/ekf.hpp"

namespace activesense::estimation {

/// The 9-state filter of the paper, state ordered as above: x.head<3>() is the position,
/// x.segment<3>(3) the velocity, x.tail<3>() the acceleration.
template <typename Scalar>
using TargetFilter = ExtendedKalmanFilter<Scalar, 9>;

/// The white-jerk constant-acceleration process model. Plain value type.
template <typename Scalar>
struct ConstantAccelerationModel {
  using Matrix9 = Eigen::Matrix<Scalar, 9, 9>;

  /// Power spectral density of the jerk, m^2/s^5, the same on every axis. Small for a
  /// free-standing object seen from a slowly moving robot; it must cover the head-frame motion
  /// that ego-motion compensation leaves out.
  Scalar jerk_psd = Scalar(0.1);

  /// Throws core::InvalidArgument for a negative or non-finite jerk_psd.
  void validate() const { core::require_non_negative("jerk_psd", jerk_psd); }

  /// F_9 for time step dt.
  static Matrix9 transition(Scalar dt) {
    Eigen::Matrix<Scalar, 3, 3> f;
    f << Scalar(1), dt, dt * dt / Scalar(2), Scalar(0), Scalar(1), dt, Scalar(0), Scalar(0), Scalar(1);
    return kron_identity(f);
  }

  /// Q_9 for time step dt.
  Matrix9 process_noise(Scalar dt) const {
    const Scalar dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
    Eigen::Matrix<Scalar, 3, 3> q;
    q << dt5 / Scalar(20), dt4 / Scalar(8), dt3 / Scalar(6), dt4 / Scalar(8), dt3 / Scalar(3), dt2 / Scalar(2),
        dt3 / Scalar(6), dt2 / Scalar(2), dt;
    return kron_identity(q * jerk_psd);
  }

  /// F P F^T computed from the block structure of F (row and column block operations,
  /// O(81) instead of two 9x9 products); equals the dense product to rounding.
  static Matrix9 propagate_covariance(const Matrix9& p, Scalar dt) {
    const Scalar half_dt2 = dt * dt / Scalar(2);
    Matrix9 fp;
    fp.template middleRows<3>(0) = p.template middleRows<3>(0) + dt * p.template middleRows<3>(3) +
                                   half_dt2 * p.template middleRows<3>(6);
    fp.template middleRows<3>(3) = p.template middleRows<3>(3) + dt * p.template middleRows<3>(6);
    fp.template middleRows<3>(6) = p.template middleRows<3>(6);
    Matrix9 fpft;
    fpft.template middleCols<3>(0) = fp.template middleCols<3>(0) + dt * fp.template middleCols<3>(3) +
                                     half_dt2 * fp.template middleCols<3>(6);
    fpft.template middleCols<3>(3) = fp.template middleCols<3>(3) + dt * fp.template middleCols<3>(6);
    fpft.template middleCols<3>(6) = fp.template middleCols<3>(6);
    return fpft;
  }

  /// Predicts the filter by dt seconds: x <- F x, P <- F P F^T + Q. dt <= 0 or non-finite is
  /// rejected (invalid_input) and leaves the filter untouched.
  PredictStatus predict(TargetFilter<Scalar>& filter, Scalar dt) const {
    if (!(dt > Scalar(0)) || !std::isfinite(dt)) return PredictStatus::invalid_input;
    const auto& x = filter.state();
    const Scalar half_dt2 = dt * dt / Scalar(2);
    Eigen::Matrix<Scalar, 9, 1> predicted;
    predicted.template head<3>() = x.template head<3>() + dt * x.template segment<3>(3) + half_dt2 * x.template tail<3>();
    predicted.template segment<3>(3) = x.template segment<3>(3) + dt * x.template tail<3>();
    predicted.template tail<3>() = x.template tail<3>();
    return filter.predict_to(predicted, propagate_covariance(filter.covariance(), dt) + process_noise(dt));
  }

 private:
  static Matrix9 kron_identity(const Eigen::Matrix<Scalar, 3, 3>& a) {
    Matrix9 result = Matrix9::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) result.template block<3, 3>(3 * i, 3 * j).diagonal().setConstant(a(i, j));
    return result;
  }
};

/// Re-expresses the belief in a head frame that moved by a known rigid motion (odometry and
/// joint encoders): a point p of the old frame is p' = R p + t in the new one, so
/// p' = R p + t, v' = R v, a' = R a, P' = T P T^T with T = blockdiag(R, R, R). (The paper let
/// the velocity absorb the robot's motion; this uses the odometry instead.) Ignores the
/// rotation rate's effect on v and a (valid for small steps). Returns false for non-finite
/// input, leaving the filter untouched.
template <typename Scalar>
bool apply_ego_motion(TargetFilter<Scalar>& filter, const Eigen::Matrix<Scalar, 3, 3>& rotation,
                      const Eigen::Matrix<Scalar, 3, 1>& translation) {
  Eigen::Matrix<Scalar, 9, 9> t = Eigen::Matrix<Scalar, 9, 9>::Zero();
  for (int block = 0; block < 3; ++block) t.template block<3, 3>(3 * block, 3 * block) = rotation;
  Eigen::Matrix<Scalar, 9, 1> offset = Eigen::Matrix<Scalar, 9, 1>::Zero();
  offset.template head<3>() = translation;
  return filter.transform(t, offset);
}

}  // namespace activesense::estimation
