#include "activesense/geometry/camera_info_file.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using activesense::core::InvalidArgument;
using activesense::core::ParseError;
using activesense::geometry::CameraInfo;
using activesense::geometry::load_camera_info;
using activesense::geometry::save_camera_info;

namespace {

std::string camera_info_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("activesense_camera_info_" + name)).string();
}

std::string written(const std::string& name, const std::string& text) {
  const std::string file = camera_info_path(name);
  std::ofstream(file) << text;
  return file;
}

// A camera_info file as ROS's camera_calibration_parsers writes it (no %YAML directive).
const std::string ros_file =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: narrow_stereo\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [430.15, 0, 311.71, 0, 430.48, 221.06, 0, 0, 1]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [-0.337, 0.119, 0.002, -0.0003, 0]\n"
    "rectification_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    "projection_matrix:\n"
    "  rows: 3\n"
    "  cols: 4\n"
    "  data: [295.53, 0, 285.55, 0, 0, 375.17, 222.14, 0, 0, 0, 1, 0]\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("camera_info: a file as ROS writes it is read, K into the intrinsics", "[geometry][camera_info]") {
  const CameraInfo info = load_camera_info(written("ros.yaml", ros_file));
  CHECK(info.camera_name == "narrow_stereo");
  CHECK(info.intrinsics.width == 640);
  CHECK(info.intrinsics.height == 480);
  CHECK(info.intrinsics.fx == 430.15);
  CHECK(info.intrinsics.fy == 430.48);
  CHECK(info.intrinsics.cx == 311.71);
  CHECK(info.intrinsics.cy == 221.06);
  CHECK(info.distortion_model == "plumb_bob");
  CHECK(info.distortion == std::vector<double>{-0.337, 0.119, 0.002, -0.0003, 0.0});
  CHECK(info.rectification == Eigen::Matrix3d::Identity());
  CHECK(info.projection(0, 0) == 295.53);
  CHECK(info.projection(1, 2) == 222.14);
  CHECK(info.projection(2, 2) == 1.0);
  // With OpenCV's directive, as RTAB-Map writes them, too; and D empty, as ROS leaves it.
  const std::string opencv_style = "%YAML:1.0\n---\n" + replaced(ros_file, "cols: 5\n  data: [-0.337, 0.119, 0.002, -0.0003, 0]",
                                                                "cols: 0\n  data: []");
  const CameraInfo without_d = load_camera_info(written("opencv.yaml", opencv_style));
  CHECK(without_d.distortion.empty());
  CHECK(without_d.intrinsics.fx == 430.15);
}

TEST_CASE("camera_info: saved files read back exactly and are plain YAML", "[geometry][camera_info]") {
  CameraInfo info = CameraInfo::pinhole({1234.5678901234567, 1230.25, 320.125, 239.875, 1280, 960}, "left \"zoom\" \\ 1");
  CHECK(info.projection.leftCols<3>() == info.intrinsics.camera_matrix());
  CHECK(info.projection.col(3).isZero());
  info.distortion = {-0.1234567890123456789, 0.05, 1e-4, -2e-4, 1e20};  // 1e20: written "1.0e+20", a float in YAML 1.1
  info.rectification(0, 1) = 0.001;
  info.projection(0, 3) = -0.1197 * 1234.5678901234567;
  const std::string file = camera_info_path("roundtrip.yaml");
  save_camera_info(file, info);
  const CameraInfo back = load_camera_info(file);
  CHECK(back.camera_name == info.camera_name);
  CHECK(back.intrinsics.fx == info.intrinsics.fx);
  CHECK(back.intrinsics.fy == info.intrinsics.fy);
  CHECK(back.intrinsics.cx == info.intrinsics.cx);
  CHECK(back.intrinsics.cy == info.intrinsics.cy);
  CHECK(back.intrinsics.width == 1280);
  CHECK(back.intrinsics.height == 960);
  CHECK(back.distortion == info.distortion);
  CHECK(back.rectification == info.rectification);
  CHECK(back.projection == info.projection);
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  CHECK(first == "image_width: 1280");  // no %YAML directive: PyYAML and yaml-cpp read it
  std::string line, text;
  while (std::getline(in, line)) text += line + "\n";
  CHECK_THAT(text, Catch::Contains("1.0e+20]"));
  // Bad values are refused before anything is written.
  CameraInfo bad = info;
  bad.intrinsics.fx = 0.0;
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.projection(1, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.distortion_model = "plumb bob";
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.distortion_model = "1st";
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.distortion.pop_back();  // 4 coefficients for plumb_bob
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.intrinsics.width = 70000;
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  bad = info;
  bad.camera_name = "line\nbreak";
  CHECK_THROWS_AS(save_camera_info(camera_info_path("bad.yaml"), bad), InvalidArgument);
  CHECK_THROWS_AS(save_camera_info("/nonexistent/folder/camera.yaml", info), ParseError);
}

TEST_CASE("camera_info: files with mistakes are refused, naming the key", "[geometry][camera_info]") {
  CHECK_THROWS_WITH(load_camera_info("/nonexistent/camera.yaml"), Catch::Contains("cannot be opened"));
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases{
      {{"image_width: 640\n", ""}, "'image_width' is missing"},
      {{"image_width: 640", "image_width: 0"}, "'image_width' must be a finite number in [1, 65536]"},
      {{"image_height: 480", "image_height: 480.5"}, "'image_height' must be an integer"},
      {{"430.15, 0, 311.71", "430.15, 2, 311.71"}, "has a skew"},
      {{"0, 0, 1]\ndistortion_model", "0, 0, 2]\ndistortion_model"}, "pinhole form"},
      {{"[430.15,", "[-430.15,"}, "positive focal lengths"},
      {{"[430.15,", "[.nan,"}, "'camera_matrix' must hold finite numbers"},
      {{"data: [430.15, 0, 311.71, 0, 430.48, 221.06, 0, 0, 1]", "data: [430.15, 0, 311.71]"},
       "'camera_matrix' declares 3 x 3 numbers, its data holds 3"},
      {{"  rows: 3\n  cols: 3\n  data: [1, 0, 0", "  rows: 2\n  cols: 3\n  data: [1, 0, 0"},
       "'rectification_matrix.rows' must be a finite number in [3, 3]"},
      {{"-0.0003, 0]", "-0.0003]"}, "'distortion_coefficients' declares 1 x 5 numbers, its data holds 4"},
      {{"cols: 5\n  data: [-0.337, 0.119, 0.002, -0.0003, 0]", "cols: 4\n  data: [-0.337, 0.119, 0.002, -0.0003]"},
       "must hold 5 numbers for 'plumb_bob', holds 4"},
      {{"distortion_model: plumb_bob", "distortion_model: 7"}, "'distortion_model' must be a string"},
      {{"projection_matrix:\n", "projection:\n"}, "'projection_matrix' is missing"},
      {{"image_width: 640", "image_width: [640"}, "malformed"},
  };
  for (const auto& [edit, message] : cases) {
    INFO(edit.first << " -> " << edit.second);
    const std::string file = written("mistake.yaml", replaced(ros_file, edit.first, edit.second));
    CHECK_THROWS_AS(load_camera_info(file), ParseError);
    CHECK_THROWS_WITH(load_camera_info(file), Catch::Contains(message));
  }
  // Without distortion_model, plumb_bob (as camera_calibration_parsers assumes); without
  // camera_name, "".
  const CameraInfo bare = load_camera_info(written("bare.yaml", replaced(replaced(ros_file, "distortion_model: plumb_bob\n", ""),
                                                                         "camera_name: narrow_stereo\n", "")));
  CHECK(bare.distortion_model == "plumb_bob");
  CHECK(bare.camera_name.empty());
  CHECK_THROWS_WITH(load_camera_info(written("name.yaml", replaced(ros_file, "camera_name: narrow_stereo", "camera_name: 7"))),
                    Catch::Contains("'camera_name' must be a string"));
  // Another model keeps its coefficients, however many.
  const CameraInfo other = load_camera_info(written("other.yaml", replaced(ros_file, "distortion_model: plumb_bob",
                                                                           "distortion_model: my_model")));
  CHECK(other.distortion.size() == 5);
}

TEST_CASE("camera_info: D as the plumb_bob the tracker undistorts by, and a lens setting as camera_info",
          "[geometry][camera_info]") {
  using activesense::geometry::plumb_bob_distortion;
  const auto d = plumb_bob_distortion("plumb_bob", {-0.337, 0.119, 0.002, -0.0003, 0.0});
  CHECK(d.coefficients() == std::array<double, 5>{-0.337, 0.119, 0.002, -0.0003, 0.0});
  CHECK(plumb_bob_distortion("plumb_bob", {}).is_zero());          // ROS leaves D empty without distortion
  CHECK(plumb_bob_distortion("equidistant", {0, 0, 0, 0}).is_zero());  // zeros under any model
  CHECK(plumb_bob_distortion("rational_polynomial", {-0.3, 0.1, 0, 0, 0.01, 0, 0, 0}).k3 == 0.01);
  CHECK_THROWS_WITH(plumb_bob_distortion("rational_polynomial", {-0.3, 0.1, 0, 0, 0, 0.2, 0, 0}),
                    Catch::Contains("k4"));
  CHECK_THROWS_WITH(plumb_bob_distortion("equidistant", {0.1, 0, 0, 0}), Catch::Contains("is not modelled"));
  CHECK_THROWS_WITH(plumb_bob_distortion("plumb_bob", {-0.3, 0.1, 0, 0}), Catch::Contains("do not fit"));
  CHECK_THROWS_AS(plumb_bob_distortion("plumb_bob", {-0.3, std::nan(""), 0, 0, 0}), activesense::core::InvalidArgument);

  std::vector<activesense::geometry::ZoomCalibrationPoint<double>> rows{{0, 500, 501, 320, 240, 0.5},
                                                                        {100, 900, 901, 322, 238, 0.5}};
  rows[1].distortion = {-0.1, 0.02, 0.0, 0.0, 0.0};
  const activesense::geometry::ZoomLensModel<double> lens(rows, 640, 480);
  const auto info = activesense::geometry::camera_info_at(lens, 100, "zoom_100");
  CHECK(info.intrinsics.fx == 900);
  CHECK(info.distortion == std::vector<double>{-0.1, 0.02, 0.0, 0.0, 0.0});
  CHECK(info.projection(0, 0) == 900);
  CHECK(info.camera_name == "zoom_100");
}
