#pragma once
/// \file
/// Lens distortion in the Brown-Conrady form that OpenCV's calibrateCamera estimates and ROS
/// calls "plumb_bob" (camera_info's D = k1 k2 p1 p2 k3). Section 2.1's observation function is
/// the pinhole projection; a real lens bends the rays on their way to the sensor, so the
/// trackers, which work on the raw image, measure distorted pixels. The target tracker maps its
/// measurements to the pinhole image before the filter (undistort_pixel) and the filter's
/// predictions back into the raw image (distort_pixel) (docs/paper_map.md, "lens distortion").

#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/geometry/intrinsics.hpp"

namespace activesense::geometry {

/// The plumb_bob distortion of one lens at one zoom setting. An undistorted normalised image
/// point x = (X/Z, Y/Z), r^2 = |x|^2, appears at
///   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + (2 p1 x y + p2 (r^2 + 2 x^2), p1 (r^2 + 2 y^2) + 2 p2 x y),
/// the pixel K x_d; as cv::projectPoints. All zeros (the default) is a pinhole. Plain value
/// type; safe to share between threads.
template <typename Scalar>
struct PlumbBobDistortion {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  Scalar k1 = Scalar(0), k2 = Scalar(0);  ///< radial
  Scalar p1 = Scalar(0), p2 = Scalar(0);  ///< tangential
  Scalar k3 = Scalar(0);                  ///< radial, 6th order

  /// D in camera_info's order k1 k2 p1 p2 k3.
  std::array<Scalar, 5> coefficients() const { return {k1, k2, p1, p2, k3}; }

  /// True for a pinhole (every coefficient zero): the maps below are then the identity.
  bool is_zero() const { return k1 == Scalar(0) && k2 == Scalar(0) && p1 == Scalar(0) && p2 == Scalar(0) && k3 == Scalar(0); }

  /// Throws core::InvalidArgument unless every coefficient is finite.
  void validate() const {
    core::require_finite("k1", k1);
    core::require_finite("k2", k2);
    core::require_finite("p1", p1);
    core::require_finite("p2", p2);
    core::require_finite("k3", k3);
  }

  /// The distorted normalised point of the undistorted one (the model above).
  Vector2 distort(const Vector2& x) const {
    const Scalar xx = x.x() * x.x(), yy = x.y() * x.y(), xy = x.x() * x.y(), r2 = xx + yy;
    const Scalar radial = Scalar(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    return {x.x() * radial + Scalar(2) * p1 * xy + p2 * (r2 + Scalar(2) * xx),
            x.y() * radial + p1 * (r2 + Scalar(2) * yy) + Scalar(2) * p2 * xy};
  }

  /// d distort / d x at x, 2 x 2.
  Eigen::Matrix<Scalar, 2, 2> distort_jacobian(const Vector2& x) const {
    const Scalar xx = x.x() * x.x(), yy = x.y() * x.y(), xy = x.x() * x.y(), r2 = xx + yy;
    const Scalar radial = Scalar(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    const Scalar dradial_dr2 = k1 + r2 * (Scalar(2) * k2 + Scalar(3) * r2 * k3);  // d radial / d r^2
    Eigen::Matrix<Scalar, 2, 2> j;
    j(0, 0) = radial + Scalar(2) * xx * dradial_dr2 + Scalar(2) * p1 * x.y() + Scalar(6) * p2 * x.x();
    j(0, 1) = Scalar(2) * xy * dradial_dr2 + Scalar(2) * p1 * x.x() + Scalar(2) * p2 * x.y();
    j(1, 0) = Scalar(2) * xy * dradial_dr2 + Scalar(2) * p1 * x.x() + Scalar(2) * p2 * x.y();
    j(1, 1) = radial + Scalar(2) * yy * dradial_dr2 + Scalar(6) * p1 * x.y() + Scalar(2) * p2 * x.x();
    return j;
  }

  /// The undistorted normalised point whose distortion is `xd`, by Newton's method on the model
  /// (from xd, to |distort(x) - xd| < 1e-12 within 20 steps). Empty for a non-finite point, where
  /// the model folds over (its Jacobian not positive definite on the way: beyond the image of
  /// the lens a calibration describes) or when it does not converge.
  std::optional<Vector2> undistort(const Vector2& xd) const {
    if (!xd.allFinite()) return std::nullopt;
    if (is_zero()) return xd;
    Vector2 x = xd;
    for (int step = 0; step < 20; ++step) {
      const Vector2 residual = distort(x) - xd;
      if (residual.template lpNorm<Eigen::Infinity>() < Scalar(1e-12)) return x;
      const Eigen::Matrix<Scalar, 2, 2> j = distort_jacobian(x);
      const Scalar det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
      if (!(det > Scalar(0)) || !(j(0, 0) > Scalar(0))) return std::nullopt;
      // The Newton step J^-1 r, by the 2 x 2 inverse.
      x -= Vector2(j(1, 1) * residual.x() - j(0, 1) * residual.y(),
                   j(0, 0) * residual.y() - j(1, 0) * residual.x()) / det;
      if (!x.allFinite()) return std::nullopt;
    }
    const Vector2 residual = distort(x) - xd;
    if (residual.template lpNorm<Eigen::Infinity>() < Scalar(1e-9)) return x;
    return std::nullopt;
  }

  /// The raw-image pixel of a pinhole-image pixel of the same intrinsics.
  Vector2 distort_pixel(const PinholeIntrinsics<Scalar>& k, const Vector2& px) const {
    if (is_zero()) return px;
    const Vector2 xd = distort(Vector2((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy));
    return {k.fx * xd.x() + k.cx, k.fy * xd.y() + k.cy};
  }

  /// The pinhole-image pixel of a raw-image pixel (as cv::undistortPoints with P = K); empty
  /// where undistort() is.
  std::optional<Vector2> undistort_pixel(const PinholeIntrinsics<Scalar>& k, const Vector2& px) const {
    if (is_zero()) return px.allFinite() ? std::optional<Vector2>(px) : std::nullopt;
    const auto x = undistort(Vector2((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy));
    if (!x) return std::nullopt;
    return Vector2(k.fx * x->x() + k.cx, k.fy * x->y() + k.cy);
  }

  template <typename Other>
  PlumbBobDistortion<Other> cast() const {
    return {Other(k1), Other(k2), Other(p1), Other(p2), Other(k3)};
  }
};

using PlumbBobDistortiond = PlumbBobDistortion<double>;

}  // namespace activesense::geometry
