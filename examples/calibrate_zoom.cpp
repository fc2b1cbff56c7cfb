// calibrate_zoom: calibrates a zoom lens from chessboard views taken at several zoom settings
// (docs/bring-up.md): per setting, the focal lengths, principal point and radial distortion by
// OpenCV's calibrateCamera; together, the lens table (geometry::ZoomLensModel) that the V4L2 lens
// and the zoom planner use, written as an activesense-lens file. A setting can also come from a
// ROS camera_info file (camera_calibration's, one per zoom setting: --camera-info POSITION=FILE).
// With --write-camera-info PREFIX, each setting's intrinsics and distortion also as a ROS
// camera_info file PREFIX<POSITION>.yaml (geometry/camera_info_file.hpp), for camera_info_manager
// and the tools that undistort.
//
//   calibrate_zoom [--setting POSITION=VIEWS ...] [--camera-info POSITION=FILE ...] [--board 9x6]
//                  [--square-m 0.025] [--sigma-px 0.5] [--out lens.yml] [--write-camera-info PREFIX]
//
// VIEWS is a folder of images or a glob; POSITION is the lens' zoom in the device's units (the
// V4L2 zoom_absolute value at which the views were taken). With one setting it only reports.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "activesense/core/error.hpp"
#include "activesense/geometry/camera_info_file.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
#include "activesense/v4l2/lens_calibration.hpp"
#include "activesense/v4l2/sequence_camera.hpp"
#include "program.hpp"

namespace as = activesense;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Calibrate a zoom lens from chessboard views at several zoom settings and write its lens table"};
  std::vector<std::string> setting_arguments, camera_info_arguments;
  std::string board_text = "9x6", out, camera_info_prefix;
  double square_m = 0.025, sigma_px = 0.5;
  auto* views_option =
      app.add_option("--setting", setting_arguments, "POSITION=VIEWS: zoom position and a folder or glob of views");
  auto* info_option = app.add_option("--camera-info", camera_info_arguments,
                                     "POSITION=FILE: a zoom setting calibrated already, as a ROS camera_info file");
  app.add_option("--board", board_text, "inner corners of the chessboard, columns x rows");
  app.add_option("--square-m", square_m, "side of one square, metres")->check(CLI::PositiveNumber);
  app.add_option("--sigma-px", sigma_px, "tracker pixel noise written into every row")->check(CLI::PositiveNumber);
  app.add_option("--out", out, "write the lens table here (needs at least two settings)");
  app.add_option("--write-camera-info", camera_info_prefix,
                 "write each setting as a ROS camera_info file PREFIX<POSITION>.yaml, with its distortion");
  if (const auto status = program::parse(app, argc, argv)) return *status;
  if (views_option->count() + info_option->count() == 0) {
    std::fprintf(stderr, "calibrate_zoom: give at least one --setting POSITION=VIEWS or --camera-info POSITION=FILE\n");
    return program::usage_error;
  }

  as::v4l2::Chessboard board;
  board.square_m = square_m;
  if (std::sscanf(board_text.c_str(), "%dx%d", &board.inner_corners.width, &board.inner_corners.height) != 2) {
    std::fprintf(stderr, "calibrate_zoom: --board must be COLUMNSxROWS, got '%s'\n", board_text.c_str());
    return program::usage_error;
  }
  // POSITION=WHAT: the position and WHAT; none when the position is not a finite number.
  const auto split = [](const std::string& argument) -> std::optional<std::pair<double, std::string>> {
    const auto equals = argument.find('=');
    if (equals == std::string::npos || equals == 0) return std::nullopt;
    char* end = nullptr;
    const double position = std::strtod(argument.c_str(), &end);
    if (end != argument.c_str() + equals || !std::isfinite(position)) return std::nullopt;
    return std::make_pair(position, argument.substr(equals + 1));
  };
  std::vector<as::v4l2::ZoomSettingCalibration> settings;
  std::printf("%10s %6s %10s %10s %9s %9s %8s %9s %9s\n", "position", "views", "fx", "fy", "cx", "cy", "rms px", "k1",
              "k2");
  const auto report = [&](const as::v4l2::ZoomSettingCalibration& setting, const std::string& position_text) {
    const auto& k = setting.intrinsics;
    if (setting.views_given > 0) {
      std::printf("%10.1f %3d/%-2d %10.2f %10.2f %9.2f %9.2f %8.3f %9.4f %9.4f\n", setting.motor_position,
                  setting.views_used, setting.views_given, k.fx, k.fy, k.cx, k.cy, setting.rms_px, setting.distortion.k1,
                  setting.distortion.k2);
    } else {
      std::printf("%10.1f %6s %10.2f %10.2f %9.2f %9.2f %8s %9.4f %9.4f\n", setting.motor_position, "file", k.fx, k.fy,
                  k.cx, k.cy, "-", setting.distortion.k1, setting.distortion.k2);
    }
    settings.push_back(setting);
    if (camera_info_prefix.empty()) return;
    const auto info = as::geometry::CameraInfo::pinhole(setting.intrinsics, "zoom_" + position_text, setting.distortion);
    const std::string file = camera_info_prefix + position_text + ".yaml";
    as::geometry::save_camera_info(file, info);
    std::printf("%10s camera_info written to %s\n", "", file.c_str());
  };
  for (const std::string& argument : camera_info_arguments) {
    const auto parts = split(argument);
    if (!parts) {
      std::fprintf(stderr, "calibrate_zoom: --camera-info must be POSITION=FILE, got '%s'\n", argument.c_str());
      return program::usage_error;
    }
    try {
      const auto info = as::geometry::load_camera_info(parts->second);
      as::v4l2::ZoomSettingCalibration setting;
      setting.motor_position = parts->first;
      setting.intrinsics = info.intrinsics;
      setting.distortion = as::geometry::plumb_bob_distortion(info.distortion_model, info.distortion);
      report(setting, argument.substr(0, argument.find('=')));
    } catch (const as::core::ParseError& e) {
      std::fprintf(stderr, "calibrate_zoom: %s\n", e.what());
      return 1;
    } catch (const as::core::InvalidArgument& e) {
      std::fprintf(stderr, "calibrate_zoom: %s: %s\n", parts->second.c_str(), e.what());
      return 1;
    }
  }
  for (const std::string& argument : setting_arguments) {
    const auto parts = split(argument);
    if (!parts) {
      std::fprintf(stderr, "calibrate_zoom: --setting must be POSITION=VIEWS, got '%s'\n", argument.c_str());
      return program::usage_error;
    }
    const auto equals = argument.find('=');
    const double position = parts->first;
    const std::string& source = parts->second;
    std::vector<cv::Mat> views;
    for (const std::string& file : as::v4l2::image_files(source)) {
      cv::Mat view = cv::imread(file, cv::IMREAD_GRAYSCALE);
      if (view.empty()) {
        std::fprintf(stderr, "calibrate_zoom: %s cannot be decoded, skipped\n", file.c_str());
        continue;
      }
      views.push_back(view);
    }
    try {
      report(as::v4l2::calibrate_zoom_setting(position, views, board), argument.substr(0, equals));
    } catch (const as::core::InvalidArgument& e) {
      std::fprintf(stderr, "calibrate_zoom: setting %s (%zu views from '%s'): %s\n", argument.substr(0, equals).c_str(),
                   views.size(), source.c_str(), e.what());
      return 1;
    }
  }
  if (out.empty()) return 0;
  try {
    as::geometry::save_lens_calibration(out, as::v4l2::zoom_lens_model(settings, sigma_px));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_zoom: cannot write the lens table: %s\n", e.what());
    return 1;
  }
  std::printf("lens table with %zu rows written to %s\n", settings.size(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("calibrate_zoom", [&] { return run(argc, argv); });
}
