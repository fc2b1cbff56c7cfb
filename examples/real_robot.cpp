// A gripping run on the hardware of docs/bring-up.md (which shows this file): two V4L2 zoom
// cameras, a head from its configuration file (a FLIR PTU's tilt, Dynamixel vergences), a
// Dynamixel gripper on the head's bus, and a base driven by its ROS driver (cmd_vel, odom).
//   real_robot my_head.yml left_lens.yml right_lens.yml classifier.yml grip_samples.txt X,Y,W,H
// X,Y,W,H: the target's region in the left image. Exit status 0 gripped, 1 failed, 2 usage.
#include <chrono>
#include <cstdio>
#include <optional>

#include <ros/ros.h>

#include "activesense/activesense.hpp"
#include "activesense/dynamixel/servo_gripper.hpp"
#include "activesense/head/head_config.hpp"
#include "activesense/ros/topic_base.hpp"
#include "activesense/v4l2/video_camera.hpp"
#include "activesense/v4l2/zoom_lens.hpp"

namespace as = activesense;

int main(int argc, char** argv) {
  ros::init(argc, argv, "real_robot");  // the base's driver speaks ROS
  cv::Rect2d region;
  if (argc != 7 || std::sscanf(argv[6], "%lf,%lf,%lf,%lf", &region.x, &region.y, &region.width, &region.height) != 4) {
    std::fprintf(stderr,
                 "usage: real_robot HEAD.yml LEFT_LENS.yml RIGHT_LENS.yml CLASSIFIER.yml SAMPLES.txt X,Y,W,H\n");
    return 2;
  }
  try {
    as::head::ConfiguredHead head(as::head::load_head_config(argv[1]));
    as::v4l2::VideoCamera left_camera({"/dev/video0", 640, 480, 25.0, "MJPG"});
    as::v4l2::VideoCamera right_camera({"/dev/video2", 640, 480, 25.0, "MJPG"});
    as::v4l2::V4l2ZoomControl left_zoom("/dev/video0"), right_zoom("/dev/video2");
    as::v4l2::ZoomLens left_lens(left_zoom, as::geometry::load_lens_calibration(argv[2]));
    as::v4l2::ZoomLens right_lens(right_zoom, as::geometry::load_lens_calibration(argv[3]));
    as::classify::WaveletPoseClassifier classifier;  // trained on turntable views (docs/classify.md)
    classifier.load(argv[4]);
    const auto learner = as::grip::load_learner<double>(argv[5]);  // rated trials (docs/grip.md)
    if (head.dynamixel() == nullptr) throw as::core::InvalidArgument("the gripper needs the head's Dynamixel bus");
    as::dynamixel::ServoGripperSettings jaws;
    jaws.jaw_id = 3;
    jaws.lift_id = 4;
    as::dynamixel::ServoGripper gripper(*head.dynamixel(), jaws);
    ros::NodeHandle node;
    as::ros::TopicBase base(node);  // cmd_vel out, odom in
    for (as::hw::Device* device : std::initializer_list<as::hw::Device*>{
             &head.head(), &left_camera, &right_camera, &left_lens, &right_lens, &gripper, &base}) {
      if (as::hw::bring_up(*device) != as::hw::DeviceStatus::ok) throw std::runtime_error("a device did not come up");
    }
    as::hw::StereoRig rig(left_camera, right_camera, left_lens, right_lens, head.head(),
                          std::chrono::milliseconds(20));  // two USB cameras are not synchronised
    const as::task::TargetSelector selector = [region](const as::hw::StereoFrame&) {
      return std::optional<cv::Rect2d>(region);
    };
    as::task::GrippingTask task({rig, base, gripper}, classifier, learner.policy(), selector);
    const as::task::TaskReport& report = task.run();
    std::printf("%s\n", report.success ? "gripped" : report.failure_message().c_str());
    return report.success ? 0 : 1;
  } catch (const std::exception& error) {  // a file or device that cannot be used: its message names it
    std::fprintf(stderr, "real_robot: %s\n", error.what());
    return 1;
  }
}
