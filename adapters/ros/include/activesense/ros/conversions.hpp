#pragma once
/// \file
/// Between ROS 1 messages and the library's types: stamps (ros::Time <-> core::Stamp, both
/// nanoseconds), topic names (with or without the leading slash), camera intrinsics and
/// distortion (sensor_msgs/CameraInfo's K and D), images (sensor_msgs/Image and CompressedImage through
/// cv_bridge), planar poses (REP 103: yaw about z) and odometry.

#include <string>

#include <Eigen/Core>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/core.hpp>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "activesense/core/time.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"
#include "activesense/hw/base.hpp"

namespace activesense::ros {

/// A ROS time as a stamp (nanoseconds since the ROS epoch).
core::Stamp to_stamp(const ::ros::Time& time);
/// A stamp as a ROS time; throws core::InvalidArgument for negative stamps or stamps beyond
/// 2^32 s, which ROS 1 cannot represent.
::ros::Time to_ros_time(core::Stamp stamp);

/// A topic name in its global form: one leading slash, no trailing one ("camera/info" and
/// "/camera/info/" are both "/camera/info"). Throws core::InvalidArgument for an empty name.
std::string global_topic(const std::string& topic);

/// The intrinsics of a CameraInfo message's K matrix and image size. Throws
/// core::InvalidArgument when K is not a pinhole matrix (zero or non-finite focal lengths,
/// non-zero skew, last row not (0 0 1)) or the size is zero.
geometry::PinholeIntrinsics<double> to_intrinsics(const sensor_msgs::CameraInfo& info);
/// The lens distortion of a CameraInfo message's model and D, by the rules of
/// geometry::plumb_bob_distortion(); throws core::InvalidArgument where it does.
geometry::PlumbBobDistortion<double> to_distortion(const sensor_msgs::CameraInfo& info);
/// A CameraInfo with K and P from the intrinsics and D from `distortion` ("plumb_bob"; zeros:
/// none). P is [K | 0]: the image is not rectified, as camera_calibration's monocular files.
sensor_msgs::CameraInfo to_camera_info(const geometry::PinholeIntrinsics<double>& intrinsics, core::Stamp stamp,
                                       const std::string& frame_id,
                                       const geometry::PlumbBobDistortion<double>& distortion = {});

/// An image message as an 8-bit image the trackers read: mono8 stays grey, colour encodings
/// become BGR. Throws core::InvalidArgument naming the encoding for anything else (16-bit,
/// float, Bayer) and for a malformed message (data size, step).
cv::Mat to_image(const sensor_msgs::Image& message);
/// A compressed image (JPEG or PNG) decoded to grey or BGR; throws core::InvalidArgument when it
/// cannot be decoded.
cv::Mat to_image(const sensor_msgs::CompressedImage& message);
/// An 8-bit grey or BGR image as a mono8 or bgr8 message; throws core::InvalidArgument for other
/// types.
sensor_msgs::Image to_image_message(const cv::Mat& image, core::Stamp stamp, const std::string& frame_id);

/// Odometry as nav_msgs/Odometry at `stamp`: the pose in `odom_frame`, the velocity in
/// `base_frame` (REP 105).
nav_msgs::Odometry to_odometry_message(const hw::Odometry& odometry, core::Stamp stamp, const std::string& odom_frame,
                                       const std::string& base_frame);

/// A pure translation from `parent` to `child` (e.g. base_link -> the head frame, the head frame
/// -> the target) as a TF transform.
geometry_msgs::TransformStamped translation_transform(const Eigen::Vector3d& translation_m, core::Stamp stamp,
                                                      const std::string& parent, const std::string& child);

/// The rotation about z by `yaw_rad` (REP 103), and back (the yaw of any quaternion's heading).
geometry_msgs::Quaternion yaw_to_quaternion(double yaw_rad);
double quaternion_to_yaw(const geometry_msgs::Quaternion& quaternion);

}  // namespace activesense::ros
