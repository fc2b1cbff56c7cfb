// Between ROS messages and the library's types: exact round trips, and clear errors for what
// cannot be converted.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/ros/conversions.hpp"

namespace as = activesense;
using Catch::Matchers::Contains;

TEST_CASE("ros conversions: topic names with and without their slashes are one topic") {
  CHECK(as::ros::global_topic("camera/image") == "/camera/image");
  CHECK(as::ros::global_topic("/camera/image") == "/camera/image");
  CHECK(as::ros::global_topic("//camera/image/") == "/camera/image");
  CHECK_THROWS_AS(as::ros::global_topic(""), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::ros::global_topic("/"), as::core::InvalidArgument);
}

TEST_CASE("ros conversions: stamps round-trip to the nanosecond, ROS 1 cannot hold negative ones") {
  for (const std::int64_t ns : {std::int64_t(0), std::int64_t(1), std::int64_t(1480227350076296237),
                                (std::int64_t(1) << 32) * 1000000000 - 1}) {
    CHECK(as::ros::to_stamp(as::ros::to_ros_time(as::core::Stamp(ns))).ns() == ns);
  }
  CHECK_THROWS_AS(as::ros::to_ros_time(as::core::Stamp(-1)), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::ros::to_ros_time(as::core::Stamp((std::int64_t(1) << 32) * 1000000000)),
                  as::core::InvalidArgument);
}

TEST_CASE("ros conversions: CameraInfo carries the intrinsics exactly, non-pinhole K is refused") {
  const as::geometry::PinholeIntrinsics<double> k{1014.343103379204, 1011.69373183754, 637.2463708126373,
                                                  469.5663779911617, 1280, 960};
  const auto info = as::ros::to_camera_info(k, as::core::Stamp(42), "cam");
  CHECK(info.header.frame_id == "cam");
  CHECK(info.header.stamp.toNSec() == 42);
  CHECK(info.P[0] == k.fx);
  const auto back = as::ros::to_intrinsics(info);
  CHECK(back.fx == k.fx);
  CHECK(back.fy == k.fy);
  CHECK(back.cx == k.cx);
  CHECK(back.cy == k.cy);
  CHECK(back.width == 1280);
  CHECK(back.height == 960);

  auto skewed = info;
  skewed.K[1] = 0.5;
  CHECK_THROWS_WITH(as::ros::to_intrinsics(skewed), Contains("pinhole"));
  auto empty = sensor_msgs::CameraInfo();  // an uncalibrated camera publishes K = 0
  CHECK_THROWS_AS(as::ros::to_intrinsics(empty), as::core::InvalidArgument);
  auto nan = info;
  nan.K[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(as::ros::to_intrinsics(nan), Contains("finite"));
  auto no_size = info;
  no_size.width = 0;
  CHECK_THROWS_AS(as::ros::to_intrinsics(no_size), as::core::InvalidArgument);
}

TEST_CASE("ros conversions: grey and colour images round-trip exactly, RGB arrives as BGR") {
  cv::Mat grey(48, 64, CV_8UC1);
  cv::randu(grey, 0, 256);
  const auto message = as::ros::to_image_message(grey, as::core::Stamp(7), "left");
  CHECK(message.encoding == sensor_msgs::image_encodings::MONO8);
  CHECK(cv::norm(as::ros::to_image(message), grey, cv::NORM_INF) == 0.0);

  cv::Mat bgr(48, 64, CV_8UC3);
  cv::randu(bgr, 0, 256);
  auto colour = as::ros::to_image_message(bgr, as::core::Stamp(7), "left");
  CHECK(colour.encoding == sensor_msgs::image_encodings::BGR8);
  CHECK(cv::norm(as::ros::to_image(colour), bgr, cv::NORM_INF) == 0.0);
  // The same pixels sent as rgb8: the channels swap back.
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  auto rgb_message = colour;
  rgb_message.encoding = sensor_msgs::image_encodings::RGB8;
  rgb_message.data.assign(rgb.data, rgb.data + rgb.total() * 3);
  CHECK(cv::norm(as::ros::to_image(rgb_message), bgr, cv::NORM_INF) == 0.0);
}

TEST_CASE("ros conversions: 16-bit, float, truncated and empty images are refused, naming the reason") {
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(3));
  auto message = as::ros::to_image_message(grey, as::core::Stamp(1), "");
  auto deep = message;
  deep.encoding = sensor_msgs::image_encodings::MONO16;
  CHECK_THROWS_WITH(as::ros::to_image(deep), Contains("mono16"));
  auto floating = message;
  floating.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  CHECK_THROWS_WITH(as::ros::to_image(floating), Contains("32FC1"));
  auto truncated = message;
  truncated.data.resize(truncated.data.size() - 1);
  CHECK_THROWS_WITH(as::ros::to_image(truncated), Contains("malformed"));
  auto empty = message;
  empty.width = 0;
  CHECK_THROWS_WITH(as::ros::to_image(empty), Contains("malformed"));
  CHECK_THROWS_AS(as::ros::to_image_message(cv::Mat(), as::core::Stamp(1), ""), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::ros::to_image_message(cv::Mat(4, 4, CV_16UC1), as::core::Stamp(1), ""),
                  as::core::InvalidArgument);
}

TEST_CASE("ros conversions: compressed PNG decodes exactly, garbage and empty data are refused") {
  cv::Mat grey(40, 30, CV_8UC1);
  cv::randu(grey, 0, 256);
  sensor_msgs::CompressedImage message;
  message.format = "png";
  cv::imencode(".png", grey, message.data);
  const cv::Mat decoded = as::ros::to_image(message);
  REQUIRE(decoded.type() == CV_8UC1);
  CHECK(cv::norm(decoded, grey, cv::NORM_INF) == 0.0);

  sensor_msgs::CompressedImage garbage;
  garbage.format = "jpeg";
  garbage.data = {0xFF, 0xD8, 0x00, 0x01, 0x02};
  CHECK_THROWS_WITH(as::ros::to_image(garbage), Contains("cannot be decoded"));
  CHECK_THROWS_WITH(as::ros::to_image(sensor_msgs::CompressedImage()), Contains("without data"));
}

TEST_CASE("ros conversions: yaw and quaternion agree over the circle") {
  for (double deg = -179.0; deg <= 180.0; deg += 7.0) {
    const double yaw = as::core::deg_to_rad(deg);
    CHECK(as::ros::quaternion_to_yaw(as::ros::yaw_to_quaternion(yaw)) == Approx(yaw).margin(1e-12));
  }
}

TEST_CASE("ros conversions: odometry and translations fill the REP 105 frames") {
  const as::hw::Odometry odometry{{1.5, -0.25, as::core::deg_to_rad(30.0)}, {0.2, 0.05, -0.1}, false, {}};
  const auto message = as::ros::to_odometry_message(odometry, as::core::Stamp(99), "odom", "base_link");
  CHECK(message.header.stamp.toNSec() == 99);
  CHECK(message.header.frame_id == "odom");
  CHECK(message.child_frame_id == "base_link");
  CHECK(message.pose.pose.position.x == 1.5);
  CHECK(message.pose.pose.position.y == -0.25);
  CHECK(as::ros::quaternion_to_yaw(message.pose.pose.orientation) == Approx(as::core::deg_to_rad(30.0)));
  CHECK(message.twist.twist.linear.x == 0.2);
  CHECK(message.twist.twist.linear.y == 0.05);
  CHECK(message.twist.twist.angular.z == -0.1);
  const auto transform = as::ros::translation_transform({0.1, 0.0, 0.8}, as::core::Stamp(5), "base_link", "head");
  CHECK(transform.header.frame_id == "base_link");
  CHECK(transform.child_frame_id == "head");
  CHECK(transform.transform.translation.z == 0.8);
  CHECK(transform.transform.rotation.w == 1.0);
}

TEST_CASE("ros conversions: D carries the distortion both ways, what the library does not model is refused") {
  const as::geometry::PinholeIntrinsics<double> k{532.8, 531.2, 342.5, 233.9, 640, 480};
  const as::geometry::PlumbBobDistortion<double> d{-0.28, 0.09, 0.0012, -0.0007, -0.012};
  const auto info = as::ros::to_camera_info(k, as::core::Stamp(7), "left_camera_optical_frame", d);
  CHECK(info.distortion_model == "plumb_bob");
  CHECK(info.D == std::vector<double>{-0.28, 0.09, 0.0012, -0.0007, -0.012});
  CHECK(as::ros::to_distortion(info).coefficients() == d.coefficients());
  CHECK(as::ros::to_camera_info(k, as::core::Stamp(7), "cam").D == std::vector<double>(5, 0.0));
  auto none = info;
  none.D.clear();
  CHECK(as::ros::to_distortion(none).is_zero());
  auto fisheye = info;
  fisheye.distortion_model = "equidistant";
  fisheye.D = {0.1, 0.01, 0.0, 0.0};
  CHECK_THROWS_WITH(as::ros::to_distortion(fisheye), Contains("not modelled"));
  auto nan = info;
  nan.D[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(as::ros::to_distortion(nan), as::core::InvalidArgument);
}
