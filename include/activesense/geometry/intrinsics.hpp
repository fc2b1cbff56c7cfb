#pragma once
/// \file
/// Pinhole intrinsics of one camera at one zoom setting (section 2.1 of the paper: the
/// observation function depends on the focal lengths in force at capture).

#include <Eigen/Core>

#include "activesense/core/check.hpp"

namespace activesense::geometry {

/// Pinhole intrinsics: focal lengths and principal point in pixels, and the image size.
/// Pixel (0, 0) is the centre of the top-left pixel, so the image spans [-0.5, width - 0.5]
/// horizontally. A point (x, y, z) of the optical frame (z forward, x right, y down) projects to
/// u = fx x / z + cx, v = fy y / z + cy. Plain value type; safe to share between threads.
template <typename Scalar>
struct PinholeIntrinsics {
  Scalar fx = Scalar(500);  ///< focal length in pixels, horizontal
  Scalar fy = Scalar(500);  ///< focal length in pixels, vertical
  Scalar cx = Scalar(319.5);  ///< principal point, pixels
  Scalar cy = Scalar(239.5);  ///< principal point, pixels
  int width = 640;   ///< image width in pixels
  int height = 480;  ///< image height in pixels

  /// Throws core::InvalidArgument unless the focal lengths are positive, the principal point is
  /// finite and the image is at least 1x1.
  void validate() const {
    core::require_positive("fx", fx);
    core::require_positive("fy", fy);
    core::require_finite("cx", cx);
    core::require_finite("cy", cy);
    core::require(width >= 1, "width", width, "must be at least 1 pixel");
    core::require(height >= 1, "height", height, "must be at least 1 pixel");
  }

  /// The 3x3 camera matrix K.
  Eigen::Matrix<Scalar, 3, 3> camera_matrix() const {
    Eigen::Matrix<Scalar, 3, 3> k;
    k << fx, Scalar(0), cx, Scalar(0), fy, cy, Scalar(0), Scalar(0), Scalar(1);
    return k;
  }

  /// True when pixel (u, v) lies at least `margin_px` inside the sensor's edges.
  bool contains(Scalar u, Scalar v, Scalar margin_px = Scalar(0)) const {
    return u >= margin_px - Scalar(0.5) && u <= Scalar(width) - Scalar(0.5) - margin_px &&
           v >= margin_px - Scalar(0.5) && v <= Scalar(height) - Scalar(0.5) - margin_px;
  }

  template <typename Other>
  PinholeIntrinsics<Other> cast() const {
    return {Other(fx), Other(fy), Other(cx), Other(cy), width, height};
  }
};

using PinholeIntrinsicsd = PinholeIntrinsics<double>;
using PinholeIntrinsicsf = PinholeIntrinsics<float>;

}  // namespace activesense::geometry
