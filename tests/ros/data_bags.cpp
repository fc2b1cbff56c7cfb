// The real ROS 1 bags of ../shared/data/rosbag-fiducials (UbiquityRobotics/fiducials' tests:
// a Raspberry Pi camera's CompressedImage JPEGs with their CameraInfo) read by the replay camera.
// The expected values were read from the bags with the rosbag Python API (an independent reader).
#include <catch2/catch.hpp>

#include <filesystem>

#include "activesense/ros/bag_replay.hpp"
#include "activesense/ros/conversions.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

struct Expected {
  const char* bag;
  const char* image_topic;
  const char* info_topic;
  int width, height;
  std::int64_t stamp_ns;
  double fx, fy, cx, cy;
  std::size_t infos;
};

}  // namespace

TEST_CASE("ros data: the fiducials bags' compressed images, stamps and intrinsics are as recorded") {
  const std::filesystem::path folder = std::filesystem::path(ACTIVESENSE_DATA_DIR) / "rosbag-fiducials";
  const Expected expected[] = {
      {"aruco_images.bag", "/raspicam_node/image/compressed", "/raspicam_node/camera_info", 1280, 960,
       1491682360314066469, 1014.343103379204, 1011.69373183754, 637.2463708126373, 469.5663779911617, 15},
      {"aruco_marker_448e803.bag", "/raspicam_node/image/compressed", "/raspicam_node/camera_info", 1280, 720,
       1480460739410128053, 1276.704618338571, 1274.342831275509, 634.8876509199106, 379.8318028940378, 1},
      // This bag names its image topic without the leading slash.
      {"fiducial_board_611_448e803.bag", "/raspicam_node/camera/image/compressed",
       "raspicam_node/camera/camera_info", 1280, 720, 1480227350076296237, 1276.704618338571, 1274.342831275509,
       634.8876509199106, 379.8318028940378, 32},
  };
  for (const Expected& e : expected) {
    INFO(e.bag);
    as::ros::BagReader bag(folder / e.bag);
    CHECK(bag.topics().at(as::ros::global_topic(e.info_topic)).messages == e.infos);
    as::ros::BagCamera camera(bag, {e.image_topic, e.info_topic, as::ros::ImageTransport::raw});
    CHECK(camera.transport() == as::ros::ImageTransport::compressed);  // the bag's type decides
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    as::hw::Frame frame;
    REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(frame.image.cols == e.width);
    CHECK(frame.image.rows == e.height);
    CHECK(frame.image.type() == CV_8UC3);
    CHECK(frame.stamp.ns() == e.stamp_ns);
    const auto& k = camera.intrinsics(frame.stamp);
    CHECK(k.fx == e.fx);
    CHECK(k.fy == e.fy);
    CHECK(k.cx == e.cx);
    CHECK(k.cy == e.cy);
    CHECK(k.width == frame.image.cols);
    CHECK(k.height == frame.image.rows);
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::end_of_stream);
  }
}
