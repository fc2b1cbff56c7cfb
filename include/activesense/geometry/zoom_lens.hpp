#pragma once
/// \file
/// The zoom lens model: a calibration table from lens motor position to the intrinsics in force
/// (focal lengths and principal point, which moves with zoom on real lenses) and to the pixel
/// noise of the tracker's measurement, with a monotone interpolation and its inverse. The
/// action of the zoom planner (section 2.1, eq. (4)-(5)) is a pair of such motor positions.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "activesense/core/check.hpp"
#include "activesense/core/monotone_cubic.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"

namespace activesense::geometry {

/// One row of a lens calibration: what a user measured at one motor position (e.g. with a
/// chessboard calibration at that zoom setting).
template <typename Scalar>
struct ZoomCalibrationPoint {
  Scalar motor_position;     ///< the lens' own zoom units (V4L2 zoom_absolute, encoder steps, ...)
  Scalar fx, fy;             ///< focal lengths in pixels
  Scalar cx, cy;             ///< principal point in pixels
  Scalar sigma_px = Scalar(0.5);  ///< standard deviation of a tracked image position, pixels
  PlumbBobDistortion<Scalar> distortion{};  ///< the lens' distortion at this setting (zeros: none measured)
};

/// Motor position <-> intrinsics and distortion of one zoom lens, from a calibration table. Focal length must
/// increase strictly with motor position (a lens that counts the other way is entered with
/// negated positions). Between rows every quantity is interpolated by a monotone cubic (PCHIP),
/// so the focal length stays monotone and focal_to_position() is its exact inverse; each
/// distortion coefficient is interpolated alike (without overshoot between rows). Outside the
/// table, positions are clamped to [min_position(), max_position()]. Immutable after
/// construction; safe to share between threads.
template <typename Scalar>
class ZoomLensModel {
 public:
  /// Throws core::InvalidArgument for fewer than 2 rows, positions not strictly increasing,
  /// focal lengths not strictly increasing, non-positive focal lengths or pixel noise,
  /// non-finite distortion coefficients, or an image size below 1x1.
  ZoomLensModel(const std::vector<ZoomCalibrationPoint<Scalar>>& table, int width, int height)
      : width_(width), height_(height),
        fx_(positions(table), values(table, &ZoomCalibrationPoint<Scalar>::fx)),
        fy_(positions(table), values(table, &ZoomCalibrationPoint<Scalar>::fy)),
        cx_(positions(table), values(table, &ZoomCalibrationPoint<Scalar>::cx)),
        cy_(positions(table), values(table, &ZoomCalibrationPoint<Scalar>::cy)),
        sigma_(positions(table), values(table, &ZoomCalibrationPoint<Scalar>::sigma_px)),
        k1_(positions(table), coefficients(table, &PlumbBobDistortion<Scalar>::k1)),
        k2_(positions(table), coefficients(table, &PlumbBobDistortion<Scalar>::k2)),
        p1_(positions(table), coefficients(table, &PlumbBobDistortion<Scalar>::p1)),
        p2_(positions(table), coefficients(table, &PlumbBobDistortion<Scalar>::p2)),
        k3_(positions(table), coefficients(table, &PlumbBobDistortion<Scalar>::k3)) {
    core::require(width >= 1 && height >= 1, "image size", std::to_string(width) + "x" + std::to_string(height),
                  "must be at least 1x1");
    for (const auto& row : table) {
      core::require_positive("fx", row.fx);
      core::require_positive("fy", row.fy);
      core::require_positive("sigma_px", row.sigma_px);
      row.distortion.validate();
    }
    for (std::size_t i = 1; i < table.size(); ++i) {
      core::require(table[i].fx > table[i - 1].fx, "fx", table[i].fx,
                    "must increase strictly with motor position");
    }
  }

  /// A simple parametric lens for the simulator and for tests: `rows` calibration rows over
  /// motor positions [0, max_position], the focal length growing geometrically from
  /// wide.fx to zoom_ratio * wide.fx (as on common zoom lenses), principal point and pixel
  /// noise constant.
  static ZoomLensModel parametric(const PinholeIntrinsics<Scalar>& wide, Scalar zoom_ratio,
                                  Scalar max_position = Scalar(1000), int rows = 11,
                                  Scalar sigma_px = Scalar(0.5)) {
    wide.validate();
    core::require(zoom_ratio > Scalar(1) && std::isfinite(zoom_ratio), "zoom_ratio", zoom_ratio,
                  "must be finite and above 1");
    core::require_positive("max_position", max_position);
    core::require(rows >= 2, "rows", rows, "must be at least 2");
    std::vector<ZoomCalibrationPoint<Scalar>> table;
    for (int i = 0; i < rows; ++i) {
      const Scalar t = Scalar(i) / Scalar(rows - 1);
      const Scalar gain = std::pow(zoom_ratio, t);
      table.push_back({t * max_position, wide.fx * gain, wide.fy * gain, wide.cx, wide.cy, sigma_px});
    }
    return ZoomLensModel(table, wide.width, wide.height);
  }

  Scalar min_position() const { return fx_.front(); }
  Scalar max_position() const { return fx_.back(); }
  Scalar min_focal_px() const { return fx_.values().front(); }
  Scalar max_focal_px() const { return fx_.values().back(); }
  int width() const { return width_; }
  int height() const { return height_; }

  /// The motor position clamped to the calibrated range.
  Scalar clamp_position(Scalar position) const {
    return std::fmin(std::fmax(position, min_position()), max_position());
  }

  /// The intrinsics in force at a motor position (clamped to the calibrated range).
  PinholeIntrinsics<Scalar> intrinsics(Scalar position) const {
    return {fx_(position), fy_(position), cx_(position), cy_(position), width_, height_};
  }

  /// The lens' distortion at a motor position (clamped to the calibrated range); zeros when the
  /// table has none.
  PlumbBobDistortion<Scalar> distortion(Scalar position) const {
    return {k1_(position), k2_(position), p1_(position), p2_(position), k3_(position)};
  }
  /// True when some row of the table carries a distortion.
  bool has_distortion() const {
    for (const auto* c : {&k1_, &k2_, &p1_, &p2_, &k3_}) {
      for (const Scalar v : c->values()) {
        if (v != Scalar(0)) return true;
      }
    }
    return false;
  }

  /// The standard deviation of a tracked image position at a motor position, pixels.
  Scalar sigma_px(Scalar position) const { return sigma_(position); }

  /// The motor position whose horizontal focal length is fx_px (clamped to the range).
  Scalar focal_to_position(Scalar fx_px) const { return fx_.inverse(fx_px); }

  /// The calibration table this model was built from (to save it, e.g. with a recorded run).
  std::vector<ZoomCalibrationPoint<Scalar>> table() const {
    std::vector<ZoomCalibrationPoint<Scalar>> rows;
    for (std::size_t i = 0; i < fx_.knots().size(); ++i) {
      rows.push_back({fx_.knots()[i], fx_.values()[i], fy_.values()[i], cx_.values()[i], cy_.values()[i],
                      sigma_.values()[i],
                      {k1_.values()[i], k2_.values()[i], p1_.values()[i], p2_.values()[i], k3_.values()[i]}});
    }
    return rows;
  }

 private:
  static std::vector<Scalar> positions(const std::vector<ZoomCalibrationPoint<Scalar>>& table) {
    std::vector<Scalar> positions;
    for (const auto& row : table) positions.push_back(row.motor_position);
    return positions;
  }
  template <typename Member>
  static std::vector<Scalar> values(const std::vector<ZoomCalibrationPoint<Scalar>>& table, Member member) {
    std::vector<Scalar> result;
    for (const auto& row : table) result.push_back(row.*member);
    return result;
  }
  template <typename Member>
  static std::vector<Scalar> coefficients(const std::vector<ZoomCalibrationPoint<Scalar>>& table, Member member) {
    std::vector<Scalar> result;
    for (const auto& row : table) result.push_back(row.distortion.*member);
    return result;
  }

  int width_, height_;
  core::MonotoneCubic<Scalar> fx_, fy_, cx_, cy_, sigma_;
  core::MonotoneCubic<Scalar> k1_, k2_, p1_, p2_, k3_;
};

using ZoomLensModeld = ZoomLensModel<double>;
using ZoomLensModelf = ZoomLensModel<float>;

}  // namespace activesense::geometry
