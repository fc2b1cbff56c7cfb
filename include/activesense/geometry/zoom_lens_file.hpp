#pragma once
/// \file
/// A zoom lens calibration table on disk (plain YAML; JSON and OpenCV FileStorage files are read
/// too, core/yaml_file.hpp): width, height and an N x 6 matrix `table_position_fx_fy_cx_cy_sigma`,
/// one row per calibrated motor position; when the calibration measured the lens' distortion, an
/// N x 5 matrix `distortion_k1_k2_p1_p2_k3` beside it, row for row (plumb_bob, camera_info's D;
/// a file without it is a lens without distortion, as files before it were read).
/// The lens calibration tool (examples/calibrate_zoom) writes it, the V4L2 lens reads it, and
/// recorded runs (adapters/replay) embed the same node per lens.

#include <string>
#include <vector>

#include "activesense/core/error.hpp"
#include "activesense/core/yaml_file.hpp"
#include "activesense/geometry/zoom_lens.hpp"

namespace activesense::geometry {

/// Writes width, height and the table into the open map of `out`.
inline void write_lens_fields(YAML::Emitter& out, const ZoomLensModel<double>& lens) {
  std::vector<double> table;
  for (const auto& r : lens.table()) table.insert(table.end(), {r.motor_position, r.fx, r.fy, r.cx, r.cy, r.sigma_px});
  out << YAML::Key << "width" << YAML::Value << lens.width() << YAML::Key << "height" << YAML::Value << lens.height()
      << YAML::Key << "table_position_fx_fy_cx_cy_sigma" << YAML::Value;
  core::emit_matrix(out, int(table.size() / 6), 6, core::FileMatrixElement::f64, table);
  if (!lens.has_distortion()) return;
  std::vector<double> distortion;
  for (const auto& r : lens.table()) {
    const auto d = r.distortion.coefficients();
    distortion.insert(distortion.end(), d.begin(), d.end());
  }
  out << YAML::Key << "distortion_k1_k2_p1_p2_k3" << YAML::Value;
  core::emit_matrix(out, int(distortion.size() / 5), 5, core::FileMatrixElement::f64, distortion);
}

/// The largest image side a lens file may declare, in pixels.
inline constexpr int max_lens_image_px = 1 << 16;

/// Reads what write_lens_fields() wrote from `node`. Throws core::ParseError naming `file` and
/// the key for a missing or malformed table (checked before it is allocated), an image side
/// outside [1, max_lens_image_px], a distortion matrix whose rows are not the table's, or a
/// calibration the model rejects (focal lengths not increasing, non-finite numbers, ...). `where` prefixes the keys in messages ("lenses[0].").
inline ZoomLensModel<double> read_lens_fields(const YAML::Node& node, const std::string& file,
                                              const std::string& where = "") {
  const core::FileKey key{file, where};
  const core::FileMatrix table = key.matrix(node, "table_position_fx_fy_cx_cy_sigma", core::FileMatrixElement::f64, 6);
  if (table.rows < 2) key.fail("table_position_fx_fy_cx_cy_sigma", "must have at least 2 rows");
  std::vector<ZoomCalibrationPoint<double>> rows;
  for (std::size_t i = 0; i < table.data.size(); i += 6) {
    const double* r = table.data.data() + i;
    rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
  }
  if (core::FileKey::has(node, "distortion_k1_k2_p1_p2_k3")) {
    const core::FileMatrix distortion =
        key.matrix(node, "distortion_k1_k2_p1_p2_k3", core::FileMatrixElement::f64, 5);
    if (distortion.rows != table.rows) {
      key.fail("distortion_k1_k2_p1_p2_k3", "must have one row per row of table_position_fx_fy_cx_cy_sigma (" +
                                                std::to_string(table.rows) + "), has " + std::to_string(distortion.rows));
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double* d = distortion.data.data() + 5 * i;
      rows[i].distortion = {d[0], d[1], d[2], d[3], d[4]};
    }
  }
  const int width = key.integer(node, "width", 1, max_lens_image_px);
  const int height = key.integer(node, "height", 1, max_lens_image_px);
  try {
    return ZoomLensModel<double>(rows, width, height);
  } catch (const core::InvalidArgument& e) {
    throw core::ParseError(file, 0, where + "lens calibration: " + e.what());
  }
}

/// Saves a lens calibration as a file of its own (format "activesense-lens", version 1).
inline void save_lens_calibration(const std::string& file, const ZoomLensModel<double>& lens) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "activesense-lens" << YAML::Key << "format_version"
      << YAML::Value << 1;
  write_lens_fields(out, lens);
  out << YAML::EndMap;
  core::write_yaml_file(file, out);
}

/// Loads a file written by save_lens_calibration(). Throws core::ParseError for a missing,
/// unreadable or malformed file.
inline ZoomLensModel<double> load_lens_calibration(const std::string& file) {
  return core::read_yaml_file(file, [&](const YAML::Node& root) {
    const core::FileKey key{file, ""};
    if (key.text(root, "format") != "activesense-lens") throw core::ParseError(file, 0, "not an activesense-lens file");
    if (key.number(root, "format_version", -1e9, 1e9) != 1) throw core::ParseError(file, 0, "format_version must be 1");
    return read_lens_fields(root, file);
  });
}

}  // namespace activesense::geometry
