// camera_info files between the library and ROS's own reader and writer
// (camera_calibration_parsers, which camera_calibration, camera_info_manager and the camera
// drivers use): a file ROS writes loads with its K and D; a file the library writes, and the
// lens table's setting as camera_info, load in ROS with the same numbers.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <camera_calibration_parsers/parse.h>

#include "activesense/geometry/camera_info_file.hpp"
#include "activesense/ros/conversions.hpp"

namespace as = activesense;
namespace fs = std::filesystem;

namespace {

fs::path temporary(const std::string& name) { return fs::temp_directory_path() / ("activesense_parsers_" + name); }

// A calibrated camera as camera_calibration publishes it: K, plumb_bob D, R = I, P = [K | 0].
sensor_msgs::CameraInfo calibrated() {
  const as::geometry::PinholeIntrinsics<double> k{1014.343103379204, 1011.69373183754, 637.2463708126373,
                                                  469.5663779911617, 1280, 960};
  return as::ros::to_camera_info(k, as::core::Stamp(0), "", {-0.3373, 0.1191, 0.00182, -0.000317, -0.0201});
}

}  // namespace

TEST_CASE("camera_info parsers: a file ROS writes loads with its K and D, exactly") {
  const auto info = calibrated();
  const fs::path file = temporary("ros_written.yaml");
  REQUIRE(camera_calibration_parsers::writeCalibration(file.string(), "left_zoom_300", info));
  const auto loaded = as::geometry::load_camera_info(file.string());
  CHECK(loaded.camera_name == "left_zoom_300");
  CHECK(loaded.intrinsics.width == 1280);
  CHECK(loaded.intrinsics.height == 960);
  // ROS writes numbers with its stream's precision; what it writes, it reads back, and so do we.
  std::string name;
  sensor_msgs::CameraInfo ros_read;
  REQUIRE(camera_calibration_parsers::readCalibration(file.string(), name, ros_read));
  CHECK(loaded.intrinsics.fx == ros_read.K[0]);
  CHECK(loaded.intrinsics.cx == ros_read.K[2]);
  CHECK(loaded.intrinsics.fy == ros_read.K[4]);
  CHECK(loaded.intrinsics.cy == ros_read.K[5]);
  CHECK(loaded.distortion == ros_read.D);
  CHECK(loaded.distortion_model == ros_read.distortion_model);
  CHECK(loaded.intrinsics.fx == Approx(info.K[0]).epsilon(1e-7));
  const auto d = as::geometry::plumb_bob_distortion(loaded.distortion_model, loaded.distortion);
  CHECK(d.k1 == Approx(-0.3373).epsilon(1e-7));
  CHECK(d.k3 == Approx(-0.0201).epsilon(1e-7));
  for (int i = 0; i < 12; ++i) CHECK(loaded.projection(i / 4, i % 4) == ros_read.P[std::size_t(i)]);
  fs::remove(file);
}

TEST_CASE("camera_info parsers: files the library writes load in ROS with the same numbers") {
  std::vector<as::geometry::ZoomCalibrationPoint<double>> rows{{0, 500.5, 501.25, 320.125, 240.5, 0.5},
                                                               {300, 1480.0, 1482.5, 322.0, 238.0, 0.5}};
  rows[0].distortion = {-0.28, 0.09, 0.0012, -0.0007, -0.012};
  const as::geometry::ZoomLensModel<double> lens(rows, 640, 480);
  const fs::path file = temporary("ours.yaml");
  as::geometry::save_camera_info(file.string(), as::geometry::camera_info_at(lens, 0.0, "right_zoom_0"));
  std::string name;
  sensor_msgs::CameraInfo info;
  REQUIRE(camera_calibration_parsers::readCalibration(file.string(), name, info));
  CHECK(name == "right_zoom_0");
  CHECK(info.width == 640);
  CHECK(info.height == 480);
  CHECK(info.K[0] == 500.5);
  CHECK(info.K[4] == 501.25);
  CHECK(info.K[2] == 320.125);
  CHECK(info.distortion_model == "plumb_bob");
  CHECK(info.D == std::vector<double>{-0.28, 0.09, 0.0012, -0.0007, -0.012});
  CHECK(info.R[0] == 1.0);
  CHECK(info.P[0] == 500.5);
  CHECK(as::ros::to_distortion(info).coefficients() == rows[0].distortion.coefficients());
  CHECK(as::ros::to_intrinsics(info).cy == 240.5);
  fs::remove(file);
}
