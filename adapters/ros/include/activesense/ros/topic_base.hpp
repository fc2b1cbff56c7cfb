#pragma once
/// \file
/// A holonomic mobile base (section 3.1) on ROS topics: geometry_msgs/Twist on cmd_vel (base
/// frame, REP 103) and nav_msgs/Odometry (the base's pose in its odom frame, REP 105).
/// read_odometry() answers a hw::ReadingTime from the odometry kept (the last 100 messages; those
/// with a non-finite pose or twist are dropped as they arrive), so that at a frame's stamp the
/// ego-motion the task applies belongs to the images; `moving` says the twist is not zero.

#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/subscriber.h>

#include "activesense/hw/base.hpp"
#include "activesense/ros/stamped_history.hpp"

namespace activesense::ros {

/// The base's topics.
struct BaseTopics {
  std::string cmd_vel = "cmd_vel";
  std::string odometry = "odom";
};

/// A base on ROS topics. Serves its own callback queue in read_odometry(); not thread-safe.
class TopicBase final : public hw::Base {
 public:
  TopicBase(const ::ros::NodeHandle& node, BaseTopics topics = {});

  hw::DeviceStatus command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds timeout) override;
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
};

}  // namespace activesense::ros
