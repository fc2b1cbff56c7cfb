#pragma once
/// \file
/// A holonomic mobile base (section 3.1) on ROS topics: geometry_msgs/Twist on cmd_vel (base
/// frame, REP 103) and nav_msgs/Odometry (the base's pose in its odom frame, REP 105). A relative
/// motion (move_relative) is driven from the odometry: each read_odometry() sends the velocity
/// that closes the remaining displacement (proportional, within the speed limits) until it is
/// within tolerance, then stops; odometry reports `moving` meanwhile. read_odometry() answers a
/// hw::ReadingTime from the odometry kept (the last 100 messages; those with a non-finite pose or
/// twist are dropped as they arrive), so that at a frame's stamp the ego-motion the task applies
/// belongs to the images; the relative motion is closed on the latest odometry.

#include <optional>
#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/subscriber.h>

#include "activesense/hw/base.hpp"
#include "activesense/ros/stamped_history.hpp"

namespace activesense::ros {

/// Topics and the relative-motion controller's parameters.
struct BaseTopics {
  std::string cmd_vel = "cmd_vel";
  std::string odometry = "odom";
  double max_speed_m_s = 0.2;
  double max_omega_rad_s = 0.5;
  double gain_per_s = 1.5;            ///< velocity per remaining displacement
  double position_tolerance_m = 0.01;
  double yaw_tolerance_rad = 0.01;
};

/// A base on ROS topics. Serves its own callback queue in read_odometry(); not thread-safe.
class TopicBase final : public hw::Base {
 public:
  TopicBase(const ::ros::NodeHandle& node, BaseTopics topics = {});

  hw::DeviceStatus command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus move_relative(const hw::Pose2& displacement, std::chrono::nanoseconds timeout) override;
  /// latest(): the newest odometry, timeout until the first message. at(s): the odometry at s,
  /// interpolated (pose, yaw on the circle, twist) between the two messages around s and
  /// stamped s; not_yet until a message at or after s arrives within the timeout, too_old
  /// before the messages kept.
  hw::DeviceStatus read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                 std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus stop() noexcept override;

 protected:
  hw::DeviceStatus on_deactivate() override { return stop(); }

 private:
  hw::DeviceStatus publish(const hw::BaseVelocity& velocity);
  BaseTopics topics_;
  ::ros::CallbackQueue queue_;
  ::ros::NodeHandle node_;
  ::ros::Publisher cmd_vel_;
  ::ros::Subscriber odometry_subscriber_;
  StampedHistory<hw::Odometry> odometry_{100};
  std::optional<hw::Pose2> relative_goal_;  // in the odom frame
};

}  // namespace activesense::ros
