// activesense_sim_bridge: the simulated robot (adapters/sim) on the robot's ROS topics
// (RobotTopics), so that activesense_node, rviz or any ROS tool run against it as against a robot.
//
// Publishes, every frame, stamped with the bridge's start time plus the simulated time:
//   stereo/{left,right}/image_raw (sensor_msgs/Image), stereo/{left,right}/camera_info (both in
//   the cameras' optical frames, head_description.hpp, which robot_state_publisher places),
//   joint_states (head tilt and vergences, zoom motors, gripper jaw and lift, with velocities;
//   the jaw's effort shows holding), odom (nav_msgs/Odometry) and TF odom -> base_link,
//   sim/target_roi (sensor_msgs/RegionOfInterest: the operator's selection of the target in the
//   left image) and sim/ground_truth (geometry_msgs/PointStamped: the object's centre in the
//   head frame; for evaluation only).
// Executes: head_controller/command, zoom_controller/command, gripper_controller/command
//   (trajectory_msgs/JointTrajectory, the last point) and cmd_vel (geometry_msgs/Twist).
// Private parameters: ~seed (1), ~robot_start_x_m (-2.5), ~robot_start_y_m (0.4),
//   ~robot_start_yaw_deg (0), ~object_yaw_deg (0), ~rate_hz (25: frames per wall second at most;
//   0 runs as fast as it can), ~frame_prefix ("").
// Before the first frame, the simulated operator points the head at the object and zooms in
// (sim::operator_selection, with the task's default template sizes), as the task's users do
// before they select a target.

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "activesense/ros/conversions.hpp"
#include "activesense/ros/head_description.hpp"
#include "activesense/ros/robot_topics.hpp"
#include "activesense/sim/operator.hpp"

namespace as = activesense;
using namespace std::chrono_literals;

namespace {

// The goal of a trajectory for the named joints: the last point's positions, and its duration.
struct JointGoal {
  std::map<std::string, double> positions;
  double duration_s = 0.0;
};

std::optional<JointGoal> last_point(const trajectory_msgs::JointTrajectory& message) {
  if (message.points.empty() || message.points.back().positions.size() != message.joint_names.size()) {
    return std::nullopt;
  }
  JointGoal goal;
  for (std::size_t i = 0; i < message.joint_names.size(); ++i) {
    goal.positions[message.joint_names[i]] = message.points.back().positions[i];
  }
  goal.duration_s = message.points.back().time_from_start.toSec();
  return goal;
}

double speed_for(double from, double to, double duration_s) {
  return duration_s > 0.0 ? std::abs(to - from) / duration_s : 0.0;
}

class SimBridge {
 public:
  SimBridge(ros::NodeHandle& node, ros::NodeHandle& private_node, const as::sim::WorldParameters& world)
      : robot_(world) {
    private_node.param<std::string>("frame_prefix", prefix_, "");
    links_ = as::ros::HeadLinks().with_prefix(prefix_);
    const as::ros::RobotTopics& t = topics_;
    left_image_ = node.advertise<sensor_msgs::Image>(t.left_camera.image, 2);
    right_image_ = node.advertise<sensor_msgs::Image>(t.right_camera.image, 2);
    left_info_ = node.advertise<sensor_msgs::CameraInfo>(t.left_camera.camera_info, 2);
    right_info_ = node.advertise<sensor_msgs::CameraInfo>(t.right_camera.camera_info, 2);
    joint_states_ = node.advertise<sensor_msgs::JointState>(t.joint_states, 10);
    odometry_ = node.advertise<nav_msgs::Odometry>(t.base.odometry, 10);
    roi_ = node.advertise<sensor_msgs::RegionOfInterest>("sim/target_roi", 2, true);
    truth_ = node.advertise<geometry_msgs::PointStamped>("sim/ground_truth", 10);
    subscriptions_.push_back(node.subscribe(t.head_commands.trajectory_topic, 10, &SimBridge::on_head, this));
    subscriptions_.push_back(node.subscribe(t.lens_commands.trajectory_topic, 10, &SimBridge::on_lens, this));
    subscriptions_.push_back(node.subscribe(t.gripper_commands.trajectory_topic, 10, &SimBridge::on_gripper, this));
    subscriptions_.push_back(node.subscribe(t.base.cmd_vel, 10, &SimBridge::on_cmd_vel, this));

    // The head frame on the base (REP 105: base_link; the head frame of StereoHead, REP 103).
    static_tf_.sendTransform(as::ros::translation_transform(world.robot.head_in_base_m,
                                                            as::ros::to_stamp(ros::Time::now()), prefix_ + "base_link",
                                                            links_.head));

    selector_ = as::sim::operator_selection(robot_);
    epoch_ = as::core::Stamp(std::int64_t(ros::Time::now().toNSec())) - (robot_.world().now() - as::core::Stamp(0));
  }

  // One frame: step the world, publish everything at its stamp.
  void step() {
    std::lock_guard<std::mutex> lock(mutex_);
    as::hw::StereoFrame frame;
    if (robot_.rig().grab(frame, 100ms) != as::hw::DeviceStatus::ok) return;
    const as::core::Stamp stamp = epoch_ + (frame.stamp - as::core::Stamp(0));
    const as::ros::RobotTopics& t = topics_;
    const auto& optical = links_.optical;  // placed by robot_state_publisher from the URDF
    left_image_.publish(as::ros::to_image_message(frame.left, stamp, optical[0]));
    right_image_.publish(as::ros::to_image_message(frame.right, stamp, optical[1]));
    left_info_.publish(
        as::ros::to_camera_info(frame.left_lens.intrinsics, stamp, optical[0], frame.left_lens.distortion));
    right_info_.publish(
        as::ros::to_camera_info(frame.right_lens.intrinsics, stamp, optical[1], frame.right_lens.distortion));

    as::hw::GripperState gripper;
    const auto at_frame = as::hw::ReadingTime::at(frame.stamp);
    robot_.gripper().read_state(gripper, at_frame, 10ms);
    const auto& g = t.gripper;
    sensor_msgs::JointState joints;
    joints.header.stamp = as::ros::to_ros_time(stamp);
    joints.name = {t.head_joints.tilt, t.head_joints.vergence_left, t.head_joints.vergence_right, t.zoom_left_joint,
                   t.zoom_right_joint, g.jaw, g.lift};
    as::hw::HeadState head;
    robot_.head().read_state(head, at_frame, 10ms);
    const double jaw =
        gripper.closed ? (gripper.holding ? 2.0 * robot_.world().jaw_half_gap_m() : g.jaw_closed) : g.jaw_open;
    joints.position = {frame.joints.tilt_rad, frame.joints.vergence_left_rad, frame.joints.vergence_right_rad,
                       frame.left_lens.position, frame.right_lens.position, jaw,
                       gripper.lifted ? g.lift_up : g.lift_down};
    const double head_speed = head.moving ? 1.0 : 0.0;
    joints.velocity = {head_speed, head_speed, head_speed, frame.left_lens.moving ? 1.0 : 0.0,
                       frame.right_lens.moving ? 1.0 : 0.0, gripper.busy ? 0.1 : 0.0, gripper.busy ? 0.1 : 0.0};
    joints.effort = {0.0, 0.0, 0.0, 0.0, 0.0, gripper.holding ? 2.0 * g.holding_effort : 0.0, 0.0};
    joint_states_.publish(joints);

    as::hw::Odometry odometry;
    robot_.base().read_odometry(odometry, at_frame, 10ms);
    const nav_msgs::Odometry odom =
        as::ros::to_odometry_message(odometry, stamp, prefix_ + "odom", prefix_ + "base_link");
    odometry_.publish(odom);
    geometry_msgs::TransformStamped base;
    base.header = odom.header;
    base.child_frame_id = odom.child_frame_id;
    base.transform.translation.x = odometry.pose.x_m;
    base.transform.translation.y = odometry.pose.y_m;
    base.transform.rotation = odom.pose.pose.orientation;
    tf_.sendTransform(base);

    const auto truth = robot_.world().truth();
    geometry_msgs::PointStamped point;
    point.header.stamp = as::ros::to_ros_time(stamp);
    point.header.frame_id = links_.head;
    point.point.x = truth.object_in_head.x();
    point.point.y = truth.object_in_head.y();
    point.point.z = truth.object_in_head.z();
    truth_.publish(point);
    if (const auto selected = selector_(frame)) {
      const cv::Rect box(cv::Point(int(std::lround(selected->x)), int(std::lround(selected->y))),
                         cv::Size(int(std::lround(selected->width)), int(std::lround(selected->height))));
      if ((box & cv::Rect(0, 0, frame.left.cols, frame.left.rows)) == box) {
        sensor_msgs::RegionOfInterest roi;
        roi.x_offset = std::uint32_t(box.x);
        roi.y_offset = std::uint32_t(box.y);
        roi.width = std::uint32_t(box.width);
        roi.height = std::uint32_t(box.height);
        roi_.publish(roi);
      }
    }
  }

 private:
  void on_head(const trajectory_msgs::JointTrajectory& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto goal = last_point(message);
    const auto& names = topics_.head_joints;
    if (!goal || goal->positions.count(names.tilt) + goal->positions.count(names.vergence_left) +
                         goal->positions.count(names.vergence_right) != 3) {
      ROS_WARN_THROTTLE(5.0, "head command without the three head joints ignored");
      return;
    }
    as::hw::HeadState now;
    robot_.head().read_state(now, as::hw::ReadingTime::latest(), 10ms);
    const as::geometry::HeadJointState<double> target{goal->positions.at(names.tilt),
                                                      goal->positions.at(names.vergence_left),
                                                      goal->positions.at(names.vergence_right)};
    const as::hw::HeadSpeeds speeds{
        speed_for(now.joints.tilt_rad, target.tilt_rad, goal->duration_s),
        std::max(speed_for(now.joints.vergence_left_rad, target.vergence_left_rad, goal->duration_s),
                 speed_for(now.joints.vergence_right_rad, target.vergence_right_rad, goal->duration_s))};
    const auto status = robot_.head().command(target, speeds, 10ms);
    if (status != as::hw::DeviceStatus::ok) ROS_WARN_THROTTLE(5.0, "head command: %s", as::hw::to_string(status));
  }

  void on_lens(const trajectory_msgs::JointTrajectory& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto goal = last_point(message);
    if (!goal) return;
    for (const auto& [joint, position] : goal->positions) {
      as::hw::Lens* lens = joint == topics_.zoom_left_joint    ? static_cast<as::hw::Lens*>(&robot_.left_lens())
                           : joint == topics_.zoom_right_joint ? static_cast<as::hw::Lens*>(&robot_.right_lens())
                                                               : nullptr;
      if (lens == nullptr || lens->command_position(position, 10ms) != as::hw::DeviceStatus::ok) {
        ROS_WARN_THROTTLE(5.0, "zoom command for '%s' to %g ignored", joint.c_str(), position);
      }
    }
  }

  void on_gripper(const trajectory_msgs::JointTrajectory& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto goal = last_point(message);
    if (!goal) return;
    const auto& g = topics_.gripper;
    auto& gripper = robot_.gripper();
    for (const auto& [joint, position] : goal->positions) {
      // The nearer of the joint's two positions says which motion is meant.
      if (joint == g.jaw) {
        std::abs(position - g.jaw_closed) < std::abs(position - g.jaw_open) ? gripper.close(10ms) : gripper.open(10ms);
      } else if (joint == g.lift) {
        std::abs(position - g.lift_up) < std::abs(position - g.lift_down) ? gripper.lift(10ms) : gripper.lower(10ms);
      }
    }
  }

  void on_cmd_vel(const geometry_msgs::Twist& twist) {
    std::lock_guard<std::mutex> lock(mutex_);
    robot_.base().command_velocity({twist.linear.x, twist.linear.y, twist.angular.z}, 10ms);
  }

  as::sim::SimRobot robot_;
  as::ros::RobotTopics topics_;
  std::string prefix_;
  as::ros::HeadLinks links_;
  as::sim::RegionSelector selector_;
  as::core::Stamp epoch_;
  std::mutex mutex_;
  ros::Publisher left_image_, right_image_, left_info_, right_info_, joint_states_, odometry_, roi_, truth_;
  std::vector<ros::Subscriber> subscriptions_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "activesense_sim_bridge");
  ros::NodeHandle node, private_node("~");
  as::sim::WorldParameters world;
  int seed = 1;
  double start_x = -2.5, start_y = 0.4, start_yaw_deg = 0.0, object_yaw_deg = 0.0, rate_hz = 25.0;
  private_node.param("seed", seed, seed);
  private_node.param("robot_start_x_m", start_x, start_x);
  private_node.param("robot_start_y_m", start_y, start_y);
  private_node.param("robot_start_yaw_deg", start_yaw_deg, start_yaw_deg);
  private_node.param("object_yaw_deg", object_yaw_deg, object_yaw_deg);
  private_node.param("rate_hz", rate_hz, rate_hz);
  world.seed = std::uint64_t(seed);
  world.robot_start = {start_x, start_y, as::core::deg_to_rad(start_yaw_deg)};
  world.object_pose.yaw_rad = as::core::deg_to_rad(object_yaw_deg);
  // The task runs in another node: its computing and ROS's transport are the real latency, and
  // the bridge publishes every frame.
  world.robot.processing_s = 0.0;
  try {
    SimBridge bridge(node, private_node, world);
    ros::AsyncSpinner spinner(1);  // commands arrive while the world renders
    spinner.start();
    ROS_INFO("activesense_sim_bridge: simulating at up to %.1f frames per second", rate_hz);
    const auto period = rate_hz > 0.0 ? std::chrono::duration<double>(1.0 / rate_hz) : std::chrono::duration<double>(0);
    auto next = std::chrono::steady_clock::now();
    while (ros::ok()) {
      bridge.step();
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      const auto now = std::chrono::steady_clock::now();
      if (next > now) {
        std::this_thread::sleep_until(next);
      } else {
        next = now;  // slower than the rate: run as fast as the rendering allows
      }
    }
  } catch (const std::exception& error) {
    ROS_FATAL("activesense_sim_bridge: %s", error.what());
    return 1;
  }
  return 0;
}
