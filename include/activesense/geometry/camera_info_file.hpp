#pragma once
/// \file
/// A camera's calibration in ROS's camera_info YAML format, the files that camera_calibration
/// writes and camera_info_manager and camera_calibration_parsers read: image_width,
/// image_height, camera_name, camera_matrix (K), distortion_model, distortion_coefficients (D),
/// rectification_matrix (R) and projection_matrix (P), each matrix as {rows, cols, data}.
/// Files with OpenCV's `%YAML:1.0` directive (as RTAB-Map writes them) and without it (as ROS
/// does) are read; save_camera_info() writes them without it, as plain YAML that PyYAML and
/// yaml-cpp read. The pinhole part of section 2.1's observation function is K; D, as plumb_bob
/// (plumb_bob_distortion()), is what the target tracker undistorts its raw-image measurements by.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/core/yaml_file.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"
#include "activesense/geometry/zoom_lens.hpp"

namespace activesense::geometry {

/// The contents of a camera_info file. Plain value type.
struct CameraInfo {
  std::string camera_name;
  PinholeIntrinsics<double> intrinsics;  ///< K and the image size
  /// "plumb_bob" (k1 k2 p1 p2 k3), "rational_polynomial" (k1 k2 p1 p2 k3 k4 k5 k6) or
  /// "equidistant" (k1 k2 k3 k4), or another model's name with its coefficients.
  std::string distortion_model = "plumb_bob";
  std::vector<double> distortion = std::vector<double>(5, 0.0);  ///< D
  Eigen::Matrix3d rectification = Eigen::Matrix3d::Identity();   ///< R
  Eigen::Matrix<double, 3, 4> projection = Eigen::Matrix<double, 3, 4>::Zero();  ///< P

  /// A camera_info of `intrinsics` with the plumb_bob `distortion` (none by default): R = I,
  /// P = [K | 0].
  static CameraInfo pinhole(const PinholeIntrinsics<double>& intrinsics, const std::string& name = "camera",
                            const PlumbBobDistortion<double>& distortion = {}) {
    CameraInfo info;
    info.camera_name = name;
    info.intrinsics = intrinsics;
    const auto d = distortion.coefficients();
    info.distortion.assign(d.begin(), d.end());
    info.projection.leftCols<3>() = intrinsics.camera_matrix();
    return info;
  }
};

/// The number of coefficients of a known distortion model, 0 for another model.
inline int distortion_coefficient_count(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  return 0;
}

/// The plumb_bob distortion of a camera_info's model and D (CameraInfo's, or a ROS message's):
/// "plumb_bob" (5 coefficients), or "rational_polynomial" (8) whose k4 k5 k6 are zero; an empty
/// D, or all zeros under any model, is none. Throws core::InvalidArgument for non-finite
/// coefficients, a count that does not fit the model, or a distortion the library does not model
/// (nonzero rational terms, "equidistant", another model), which undistorting as plumb_bob would
/// get wrong.
inline PlumbBobDistortion<double> plumb_bob_distortion(const std::string& model, const std::vector<double>& d) {
  for (const double value : d) core::require_finite("distortion coefficient", value);
  if (std::all_of(d.begin(), d.end(), [](double value) { return value == 0.0; })) return {};
  const std::size_t count = model == "plumb_bob" ? 5 : model == "rational_polynomial" ? 8 : 0;
  core::require(count > 0, "distortion_model", model,
                "is not modelled (plumb_bob, and rational_polynomial without k4-k6, are)");
  core::require(d.size() == count, "distortion coefficients", d.size(), "do not fit '" + model + "'");
  core::require(count == 5 || (d[5] == 0.0 && d[6] == 0.0 && d[7] == 0.0), "rational_polynomial k4", d[5],
                "(and k5, k6) must be zero: the rational terms are not modelled");
  return {d[0], d[1], d[2], d[3], d[4]};
}

/// A camera_info of one zoom setting: K and D of the lens model at `position`, R = I, P = [K | 0].
inline CameraInfo camera_info_at(const ZoomLensModel<double>& lens, double position, const std::string& name) {
  return CameraInfo::pinhole(lens.intrinsics(position), name, lens.distortion(position));
}

/// Reads a camera_info file. Throws core::ParseError naming the file and the key for a missing
/// key, a matrix of the wrong size or with non-finite numbers, a K with skew or without the
/// pinhole form [fx 0 cx; 0 fy cy; 0 0 1], focal lengths that are not positive, an image side
/// outside [1, 65536], or a coefficient count that does not fit the known distortion model.
inline CameraInfo load_camera_info(const std::string& file) {
  return core::read_yaml_file(file, [&](const YAML::Node& root) {
    const core::FileKey key{file, ""};
    CameraInfo info;
    // camera_name may be left out (camera_calibration_parsers takes "" then).
    if (key.has(root, "camera_name")) info.camera_name = key.text(root, "camera_name");
    info.intrinsics.width = key.integer(root, "image_width", 1, 1 << 16);
    info.intrinsics.height = key.integer(root, "image_height", 1, 1 << 16);
    const std::vector<double> k = key.numbers(root, "camera_matrix", 3, 3);
    if (k[1] != 0.0) key.fail("camera_matrix", "has a skew (K[0][1] is not 0): not supported");
    if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
      key.fail("camera_matrix", "must have the pinhole form [fx 0 cx; 0 fy cy; 0 0 1]");
    }
    if (!(k[0] > 0.0) || !(k[4] > 0.0)) key.fail("camera_matrix", "must have positive focal lengths");
    info.intrinsics.fx = k[0];
    info.intrinsics.cx = k[2];
    info.intrinsics.fy = k[4];
    info.intrinsics.cy = k[5];
    // Without a model camera_calibration_parsers assumes plumb_bob, and so does this reader.
    info.distortion_model = key.has(root, "distortion_model") ? key.text(root, "distortion_model", true) : "plumb_bob";
    info.distortion = key.numbers(root, "distortion_coefficients", 1, -1);
    const int expected = distortion_coefficient_count(info.distortion_model);
    // ROS leaves D empty for a camera without distortion.
    if (expected != 0 && !info.distortion.empty() && int(info.distortion.size()) != expected) {
      key.fail("distortion_coefficients", "must hold " + std::to_string(expected) + " numbers for '" +
                                              info.distortion_model + "', holds " +
                                              std::to_string(info.distortion.size()));
    }
    info.rectification = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        key.numbers(root, "rectification_matrix", 3, 3).data());
    info.projection = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(
        key.numbers(root, "projection_matrix", 3, 4).data());
    return info;
  });
}

/// Writes `info` as a camera_info file (plain YAML, numbers with 17 significant digits, so that
/// load_camera_info() reads back the same doubles). Throws core::InvalidArgument for intrinsics
/// that do not validate or non-finite numbers, core::ParseError when the file cannot be written.
inline void save_camera_info(const std::string& file, const CameraInfo& info) {
  info.intrinsics.validate();
  const auto row_major = [](const auto& m) {
    std::vector<double> data;
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) data.push_back(m(r, c));
    }
    return data;
  };
  const std::vector<double> rectification = row_major(info.rectification), projection = row_major(info.projection);
  for (const auto* values : {&info.distortion, &rectification, &projection}) {
    for (const double v : *values) core::require_finite("camera_info number", v);
  }
  core::require(info.intrinsics.width <= 1 << 16 && info.intrinsics.height <= 1 << 16, "image size",
                info.intrinsics.width, "must be at most 65536 x 65536");
  const bool plain_word = !info.distortion_model.empty() &&
                          std::all_of(info.distortion_model.begin(), info.distortion_model.end(), [](char c) {
                            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
                          }) &&
                          !(info.distortion_model[0] >= '0' && info.distortion_model[0] <= '9');
  core::require(plain_word, "distortion_model", info.distortion_model, "must be a word of letters, digits and _");
  const int expected = distortion_coefficient_count(info.distortion_model);
  core::require(expected == 0 || info.distortion.empty() || int(info.distortion.size()) == expected,
                "distortion", info.distortion.size(), "must hold as many coefficients as its model has");
  std::string name;  // double-quoted: ", \ escaped, control characters refused
  for (const char c : info.camera_name) {
    core::require(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f, "camera_name", info.camera_name,
                  "must not hold control characters");
    if (c == '"' || c == '\\') name += '\\';
    name += c;
  }
  std::ofstream out(file);
  if (!out) throw core::ParseError(file, 0, "cannot be written");
  const auto matrix = [&](const char* key, int rows, int cols, const std::vector<double>& data) {
    out << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: [";
    for (std::size_t i = 0; i < data.size(); ++i) out << (i ? ", " : "") << core::yaml_number(data[i]);
    out << "]\n";
  };
  const auto& k = info.intrinsics;
  out << "image_width: " << k.width << "\nimage_height: " << k.height << "\ncamera_name: \"" << name << "\"\n";
  matrix("camera_matrix", 3, 3, {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0});
  out << "distortion_model: " << info.distortion_model << "\n";
  matrix("distortion_coefficients", 1, int(info.distortion.size()), info.distortion);
  matrix("rectification_matrix", 3, 3, rectification);
  matrix("projection_matrix", 3, 4, projection);
  if (!out) throw core::ParseError(file, 0, "cannot be written");
}

}  // namespace activesense::geometry
