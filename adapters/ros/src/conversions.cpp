#include "activesense/ros/conversions.hpp"

#include <cmath>
#include <limits>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/geometry/camera_info_file.hpp"

namespace activesense::ros {

core::Stamp to_stamp(const ::ros::Time& time) { return core::Stamp(std::int64_t(time.toNSec())); }

::ros::Time to_ros_time(core::Stamp stamp) {
  constexpr std::int64_t limit_ns = (std::int64_t(1) << 32) * 1000000000;
  core::require(stamp.ns() >= 0 && stamp.ns() < limit_ns, "stamp_ns", double(stamp.ns()),
                "must be in [0, 2^32 s) for a ROS 1 time");
  ::ros::Time time;
  time.fromNSec(std::uint64_t(stamp.ns()));
  return time;
}

std::string global_topic(const std::string& topic) {
  std::string name = topic;
  while (!name.empty() && name.back() == '/') name.pop_back();
  std::size_t first = 0;
  while (first < name.size() && name[first] == '/') ++first;
  name = name.substr(first);
  core::require(!name.empty(), "topic", 0, "must name a topic");
  return "/" + name;
}

geometry::PinholeIntrinsics<double> to_intrinsics(const sensor_msgs::CameraInfo& info) {
  const auto& k = info.K;
  for (const double value : k) core::require_finite("CameraInfo.K", value);
  core::require(k[1] == 0.0 && k[3] == 0.0 && k[6] == 0.0 && k[7] == 0.0 && k[8] == 1.0, "CameraInfo.K", k[8],
                "must be a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  core::require(info.width > 0 && info.height > 0, "CameraInfo.width", double(info.width),
                "and height must be positive");
  geometry::PinholeIntrinsics<double> intrinsics;
  intrinsics.fx = k[0];
  intrinsics.fy = k[4];
  intrinsics.cx = k[2];
  intrinsics.cy = k[5];
  intrinsics.width = int(info.width);
  intrinsics.height = int(info.height);
  intrinsics.validate();
  return intrinsics;
}

geometry::PlumbBobDistortion<double> to_distortion(const sensor_msgs::CameraInfo& info) {
  return geometry::plumb_bob_distortion(info.distortion_model, info.D);
}

sensor_msgs::CameraInfo to_camera_info(const geometry::PinholeIntrinsics<double>& intrinsics, core::Stamp stamp,
                                       const std::string& frame_id,
                                       const geometry::PlumbBobDistortion<double>& distortion) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = to_ros_time(stamp);
  info.header.frame_id = frame_id;
  info.width = std::uint32_t(intrinsics.width);
  info.height = std::uint32_t(intrinsics.height);
  info.distortion_model = "plumb_bob";
  const auto d = distortion.coefficients();
  info.D.assign(d.begin(), d.end());
  info.K = {intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {intrinsics.fx, 0.0, intrinsics.cx, 0.0, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

namespace {

// Grey stays grey; any colour becomes BGR; everything else is refused.
cv::Mat to_eight_bit(const cv_bridge::CvImageConstPtr& image, const std::string& encoding) {
  if (image->image.type() == CV_8UC1) return image->image;
  if (image->image.type() == CV_8UC3 && encoding == sensor_msgs::image_encodings::BGR8) return image->image;
  throw core::InvalidArgument("image encoding '" + encoding + "' is not 8-bit grey or colour");
}

}  // namespace

cv::Mat to_image(const sensor_msgs::Image& message) {
  namespace enc = sensor_msgs::image_encodings;
  const std::string& encoding = message.encoding;
  const bool grey = encoding == enc::MONO8 || encoding == enc::TYPE_8UC1;
  const bool colour = encoding == enc::BGR8 || encoding == enc::RGB8 || encoding == enc::BGRA8 || encoding == enc::RGBA8;
  if (!grey && !colour) throw core::InvalidArgument("image encoding '" + encoding + "' is not 8-bit grey or colour");
  const std::size_t channels = grey ? 1 : std::size_t(enc::numChannels(encoding));
  if (message.width == 0 || message.height == 0 || message.step < message.width * channels ||
      message.data.size() != std::size_t(message.step) * message.height) {
    throw core::InvalidArgument("malformed image message: " + std::to_string(message.width) + "x" +
                                std::to_string(message.height) + ", step " + std::to_string(message.step) + ", " +
                                std::to_string(message.data.size()) + " bytes");
  }
  try {
    if (grey) return cv_bridge::toCvCopy(message, encoding == enc::MONO8 ? enc::MONO8 : "")->image;
    return to_eight_bit(cv_bridge::toCvCopy(message, enc::BGR8), enc::BGR8);
  } catch (const cv_bridge::Exception& error) {
    throw core::InvalidArgument(std::string("image message: ") + error.what());
  }
}

cv::Mat to_image(const sensor_msgs::CompressedImage& message) {
  if (message.data.empty()) throw core::InvalidArgument("compressed image message without data");
  try {
    const cv_bridge::CvImageConstPtr image = cv_bridge::toCvCopy(message);
    if (image->image.empty()) throw core::InvalidArgument("compressed image (" + message.format + ") cannot be decoded");
    return to_eight_bit(image, image->encoding);
  } catch (const cv_bridge::Exception& error) {
    throw core::InvalidArgument("compressed image (" + message.format + ") cannot be decoded: " + error.what());
  } catch (const cv::Exception& error) {
    throw core::InvalidArgument("compressed image (" + message.format + ") cannot be decoded: " + error.what());
  }
}

sensor_msgs::Image to_image_message(const cv::Mat& image, core::Stamp stamp, const std::string& frame_id) {
  namespace enc = sensor_msgs::image_encodings;
  core::require(!image.empty() && (image.type() == CV_8UC1 || image.type() == CV_8UC3), "image type",
                double(image.type()), "must be 8-bit grey or BGR");
  std_msgs::Header header;
  header.stamp = to_ros_time(stamp);
  header.frame_id = frame_id;
  sensor_msgs::Image message;
  cv_bridge::CvImage(header, image.type() == CV_8UC1 ? enc::MONO8 : enc::BGR8, image).toImageMsg(message);
  return message;
}

nav_msgs::Odometry to_odometry_message(const hw::Odometry& odometry, core::Stamp stamp, const std::string& odom_frame,
                                       const std::string& base_frame) {
  nav_msgs::Odometry message;
  message.header.stamp = to_ros_time(stamp);
  message.header.frame_id = odom_frame;
  message.child_frame_id = base_frame;
  message.pose.pose.position.x = odometry.pose.x_m;
  message.pose.pose.position.y = odometry.pose.y_m;
  message.pose.pose.orientation = yaw_to_quaternion(odometry.pose.yaw_rad);
  message.twist.twist.linear.x = odometry.velocity.vx_m_s;
  message.twist.twist.linear.y = odometry.velocity.vy_m_s;
  message.twist.twist.angular.z = odometry.velocity.omega_rad_s;
  return message;
}

geometry_msgs::TransformStamped translation_transform(const Eigen::Vector3d& translation_m, core::Stamp stamp,
                                                      const std::string& parent, const std::string& child) {
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = to_ros_time(stamp);
  transform.header.frame_id = parent;
  transform.child_frame_id = child;
  transform.transform.translation.x = translation_m.x();
  transform.transform.translation.y = translation_m.y();
  transform.transform.translation.z = translation_m.z();
  transform.transform.rotation.w = 1.0;
  return transform;
}

geometry_msgs::Quaternion yaw_to_quaternion(double yaw_rad) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw_rad);
  q.w = std::cos(0.5 * yaw_rad);
  return q;
}

double quaternion_to_yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace activesense::ros
