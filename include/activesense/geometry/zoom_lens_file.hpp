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

/// Reads what write_lens_fields() wrote from `node`. Throws core::ParseError naming `file` for
/// a missing or malformed table or a calibration the model rejects (focal lengths not
/// increasing, ...).
inline ZoomLensModel<double> read_lens_fields(const cv::FileNode& node, const std::string& file) {
  cv::Mat table;
  try {
    node["table_position_fx_fy_cx_cy_sigma"] >> table;
  } catch (const cv::Exception& e) {
    throw core::ParseError(file, 0, "malformed lens table: " + e.msg);
  }
  if (table.cols != 6 || table.rows < 2 || table.type() != CV_64F) {
    throw core::ParseError(file, 0, "the lens table table_position_fx_fy_cx_cy_sigma must be N x 6 doubles, N >= 2");
  }
  std::vector<ZoomCalibrationPoint<double>> rows;
  for (int i = 0; i < table.rows; ++i) {
    const double* r = table.ptr<double>(i);
    rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
  }
  try {
    return ZoomLensModel<double>(rows, int(node["width"]), int(node["height"]));
  } catch (const core::InvalidArgument& e) {
    throw core::ParseError(file, 0, std::string("lens calibration: ") + e.what());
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
  try {
    cv::FileStorage fs(file, cv::FileStorage::READ);
    if (!fs.isOpened()) throw core::ParseError(file, 0, "cannot be opened");
    if (std::string(fs["format"]) != "activesense-lens") throw core::ParseError(file, 0, "not an activesense-lens file");
    if (int(fs["format_version"]) != 1) throw core::ParseError(file, 0, "format_version must be 1");
    return read_lens_fields(fs.root(), file);
  } catch (const cv::Exception& e) {
    throw core::ParseError(file, 0, "malformed: " + e.msg);
  }
}

}  // namespace activesense::geometry
