// RTAB-Map's rectified stereo calibration (../shared/data/rtabmap-stereo, camera_info files with
// OpenCV's directive): read as the files state, and the baseline from the right camera's P.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "activesense/geometry/camera_info_file.hpp"

TEST_CASE("camera_info data: RTAB-Map's stereo pair, fx = fy = 487.6 and a baseline of 0.1197 m",
          "[geometry][camera_info][data]") {
  const std::string dir = std::string(ACTIVESENSE_DATA_DIR) + "/rtabmap-stereo/stereo_rect/";
  const auto left = activesense::geometry::load_camera_info(dir + "stereo_left.yaml");
  const auto right = activesense::geometry::load_camera_info(dir + "stereo_right.yaml");
  CHECK(left.camera_name == "stereo_left");
  CHECK(right.camera_name == "stereo_right");
  for (const auto* info : {&left, &right}) {
    CHECK(info->intrinsics.width == 640);
    CHECK(info->intrinsics.height == 480);
    CHECK(info->intrinsics.fx == 4.8760873413085938e+02);
    CHECK(info->intrinsics.fy == 4.8760873413085938e+02);
    CHECK(info->distortion_model == "plumb_bob");
    CHECK(info->distortion.size() == 5);
  }
  CHECK(left.intrinsics.cx == 3.1811621093750000e+02);
  CHECK(left.projection(0, 3) == 0.0);
  // P's Tx = -fx B for the right camera of a rectified pair.
  const double baseline_m = -right.projection(0, 3) / right.projection(0, 0);
  CHECK(baseline_m == Approx(0.1197).margin(5e-5));
}
