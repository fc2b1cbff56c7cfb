// Real data for the v4l2 component: ../shared/data/visp-mire2 played as a camera, and one zoom
// setting calibrated from the OpenCV chessboard samples. Registered only when the data is found.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include "activesense/v4l2/lens_calibration.hpp"
#include "activesense/v4l2/sequence_camera.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

TEST_CASE("visp-mire2 plays as a camera: 200 grey frames 384x288, stamped at 25 frames/s", "[v4l2][data]") {
  as::v4l2::SequenceCamera camera({std::string(ACTIVESENSE_DATA_DIR) + "/visp-mire2", 25.0});
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  CHECK(camera.frame_count() == 200);
  as::hw::Frame frame;
  int frames = 0;
  while (camera.grab(frame, 10ms) == DeviceStatus::ok) {
    CHECK(frame.image.size() == cv::Size(384, 288));
    CHECK(frame.image.type() == CV_8UC1);
    CHECK(frame.stamp.ns() == frames * 40'000'000LL);
    ++frames;
  }
  CHECK(frames == 200);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::end_of_stream);
}

TEST_CASE("One zoom setting calibrated from the OpenCV chessboard samples", "[v4l2][data][calibration]") {
  std::vector<cv::Mat> views;
  for (const auto& file : as::v4l2::image_files(std::string(ACTIVESENSE_DATA_DIR) + "/opencv-stereo/left*.jpg")) {
    views.push_back(cv::imread(file, cv::IMREAD_GRAYSCALE));
  }
  REQUIRE(views.size() == 13);
  const auto setting = as::v4l2::calibrate_zoom_setting(0, views, {{9, 6}, 0.025});
  INFO("fx " << setting.intrinsics.fx << " fy " << setting.intrinsics.fy << " cx " << setting.intrinsics.cx << " cy "
             << setting.intrinsics.cy << " rms " << setting.rms_px);
  CHECK(setting.views_used == 13);
  // OpenCV's own sample calibration of these images gives fx = fy = 536 px, c = (342, 235).
  CHECK(std::fabs(setting.intrinsics.fx - 536) < 10);
  CHECK(std::fabs(setting.intrinsics.fy - 536) < 10);
  CHECK(std::fabs(setting.intrinsics.cx - 342) < 10);
  CHECK(std::fabs(setting.intrinsics.cy - 235) < 10);
  CHECK(setting.rms_px < 0.5);
}
