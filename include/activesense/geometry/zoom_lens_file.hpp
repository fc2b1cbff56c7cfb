#pragma once
/// \file
/// A zoom lens calibration table on disk (OpenCV FileStorage, YAML or JSON): width, height and
/// an N x 6 matrix `table_position_fx_fy_cx_cy_sigma`, one row per calibrated motor position.
/// The lens calibration tool (examples/calibrate_zoom) writes it, the V4L2 lens reads it, and
/// recorded runs (adapters/replay) embed the same node per lens.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "activesense/core/error.hpp"
#include "activesense/core/file_storage.hpp"
#include "activesense/geometry/zoom_lens.hpp"

namespace activesense::geometry {

/// Writes width, height and the table into the open map of `fs`.
inline void write_lens_fields(cv::FileStorage& fs, const ZoomLensModel<double>& lens) {
  const auto rows = lens.table();
  cv::Mat table(int(rows.size()), 6, CV_64F);
  for (int i = 0; i < table.rows; ++i) {
    const auto& r = rows[std::size_t(i)];
    const double values[6] = {r.motor_position, r.fx, r.fy, r.cx, r.cy, r.sigma_px};
    for (int j = 0; j < 6; ++j) table.at<double>(i, j) = values[j];
  }
  fs << "width" << lens.width() << "height" << lens.height() << "table_position_fx_fy_cx_cy_sigma" << table;
}

/// The largest image side a lens file may declare, in pixels.
inline constexpr int max_lens_image_px = 1 << 16;

/// Reads what write_lens_fields() wrote from `node`. Throws core::ParseError naming `file` and
/// the key for a missing or malformed table (checked before it is allocated), an image side
/// outside [1, max_lens_image_px] or a calibration the model rejects (focal lengths not
/// increasing, ...). `where` prefixes the keys in messages ("lenses[0].").
inline ZoomLensModel<double> read_lens_fields(const cv::FileNode& node, const std::string& file,
                                              const std::string& where = "") {
  const core::FileKey key{file, where};
  const cv::Mat table = key.matrix(node, "table_position_fx_fy_cx_cy_sigma", CV_64F, 6);
  if (table.rows < 2) key.fail("table_position_fx_fy_cx_cy_sigma", "must have at least 2 rows");
  std::vector<ZoomCalibrationPoint<double>> rows;
  for (int i = 0; i < table.rows; ++i) {
    const double* r = table.ptr<double>(i);
    rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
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
  cv::FileStorage fs(file, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw core::ParseError(file, 0, "cannot be written");
  fs << "format" << "activesense-lens" << "format_version" << 1;
  write_lens_fields(fs, lens);
}

/// Loads a file written by save_lens_calibration(). Throws core::ParseError for a missing,
/// unreadable or malformed file.
inline ZoomLensModel<double> load_lens_calibration(const std::string& file) {
  return core::read_file_storage(file, [&](cv::FileStorage& fs) {
    const core::FileKey key{file, ""};
    if (key.text(fs.root(), "format") != "activesense-lens") throw core::ParseError(file, 0, "not an activesense-lens file");
    if (key.number(fs.root(), "format_version", -1e9, 1e9) != 1) throw core::ParseError(file, 0, "format_version must be 1");
    return read_lens_fields(fs.root(), file);
  });
}

}  // namespace activesense::geometry
