#include "activesense/ros/bag_recorder.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>

#include "activesense/core/error.hpp"
#include "activesense/ros/conversions.hpp"

namespace activesense::ros {

class BagRecorder::Impl {
 public:
  rosbag::Bag bag;
  std::string file;
  RobotTopics topics;
  std::string frame_prefix;

  template <typename Message>
  void write(const std::string& topic, core::Stamp stamp, const Message& message) {
    try {
      bag.write(global_topic(topic), std::max(to_ros_time(stamp), ::ros::Time(0, 1)), message);
    } catch (const rosbag::BagException& error) {
      throw core::ParseError(file, 0, std::string("writing ") + global_topic(topic) + ": " + error.what());
    }
  }
};

BagRecorder::BagRecorder(const std::filesystem::path& file, RobotTopics topics, std::string frame_prefix)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file.string();
  impl_->topics = std::move(topics);
  impl_->frame_prefix = std::move(frame_prefix);
  try {
    impl_->bag.open(file.string(), rosbag::bagmode::Write);
  } catch (const rosbag::BagException& error) {
    throw core::ParseError(file.string(), 0, std::string("cannot write the bag: ") + error.what());
  }
}

BagRecorder::~BagRecorder() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; close() reports the error to callers who call it.
  }
}

void BagRecorder::close() {
  if (impl_->bag.isOpen()) impl_->bag.close();
}

void BagRecorder::write(const hw::StereoFrame& frame) {
  const RobotTopics& t = impl_->topics;
  const std::string& prefix = impl_->frame_prefix;
  impl_->write(t.left_camera.image, frame.stamp, to_image_message(frame.left, frame.stamp, prefix + "left_camera"));
  impl_->write(t.left_camera.camera_info, frame.stamp,
               to_camera_info(frame.left_lens.intrinsics, frame.stamp, prefix + "left_camera", frame.left_lens.distortion));
  impl_->write(t.right_camera.image, frame.stamp,
               to_image_message(frame.right, frame.stamp, prefix + "right_camera"));
  impl_->write(t.right_camera.camera_info, frame.stamp,
               to_camera_info(frame.right_lens.intrinsics, frame.stamp, prefix + "right_camera", frame.right_lens.distortion));
  sensor_msgs::JointState joints;
  joints.header.stamp = to_ros_time(frame.stamp);
  joints.name = {t.head_joints.tilt, t.head_joints.vergence_left, t.head_joints.vergence_right, t.zoom_left_joint,
                 t.zoom_right_joint};
  joints.position = {frame.joints.tilt_rad, frame.joints.vergence_left_rad, frame.joints.vergence_right_rad,
                     frame.left_lens.position, frame.right_lens.position};
  impl_->write(t.joint_states, frame.stamp, joints);
  ++frames_;
}

void BagRecorder::write(const hw::Odometry& odometry) {
  impl_->write(impl_->topics.base.odometry, odometry.stamp,
               to_odometry_message(odometry, odometry.stamp, impl_->frame_prefix + "odom",
                                   impl_->frame_prefix + "base_link"));
}

}  // namespace activesense::ros
