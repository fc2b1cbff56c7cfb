#include "activesense/ros/topic_base.hpp"

#include <cmath>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "activesense/core/angles.hpp"
#include "activesense/ros/callback_wait.hpp"
#include "activesense/ros/conversions.hpp"

namespace activesense::ros {

namespace {

// The odometry a fraction f of the way from a to b, stamped `stamp`.
hw::Odometry interpolate(const hw::Odometry& a, const hw::Odometry& b, double f, core::Stamp stamp) {
  const auto mix = [f](double x, double y) { return x + f * (y - x); };
  hw::Odometry odometry;
  odometry.pose = {mix(a.pose.x_m, b.pose.x_m), mix(a.pose.y_m, b.pose.y_m),
                   core::wrap_pi(a.pose.yaw_rad + f * core::circular_difference(b.pose.yaw_rad, a.pose.yaw_rad))};
  odometry.velocity = {mix(a.velocity.vx_m_s, b.velocity.vx_m_s), mix(a.velocity.vy_m_s, b.velocity.vy_m_s),
                       mix(a.velocity.omega_rad_s, b.velocity.omega_rad_s)};
  odometry.stamp = stamp;
  return odometry;
}

}  // namespace

TopicBase::TopicBase(const ::ros::NodeHandle& node, BaseTopics topics) : topics_(std::move(topics)), node_(node) {
  node_.setCallbackQueue(&queue_);
  cmd_vel_ = node_.advertise<geometry_msgs::Twist>(topics_.cmd_vel, 10);
  odometry_subscriber_ = node_.subscribe<nav_msgs::Odometry>(
      topics_.odometry, 10, [this](const nav_msgs::OdometryConstPtr& m) {
        hw::Odometry odometry;
        odometry.pose = {m->pose.pose.position.x, m->pose.pose.position.y, quaternion_to_yaw(m->pose.pose.orientation)};
        odometry.velocity = {m->twist.twist.linear.x, m->twist.twist.linear.y, m->twist.twist.angular.z};
        odometry.stamp = to_stamp(m->header.stamp);
        if (odometry.pose.all_finite() && odometry.velocity.all_finite()) odometry_.insert(odometry.stamp, odometry);
      });
}

hw::DeviceStatus TopicBase::publish(const hw::BaseVelocity& velocity) {
  if (!::ros::ok()) return hw::DeviceStatus::fault;
  geometry_msgs::Twist twist;
  twist.linear.x = velocity.vx_m_s;
  twist.linear.y = velocity.vy_m_s;
  twist.angular.z = velocity.omega_rad_s;
  cmd_vel_.publish(twist);
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus TopicBase::command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!velocity.all_finite()) return hw::DeviceStatus::invalid_argument;
  return publish(velocity);
}

hw::DeviceStatus TopicBase::read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                          std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  const auto& stamp = when.stamp();
  // Heard at all and, for a stamp, heard at or after it.
  if (!serve_until(queue_, std::chrono::steady_clock::now() + timeout,
                   [&] { return !odometry_.empty() && !(stamp && odometry_.latest_stamp() < *stamp); })) {
    return stamp ? hw::DeviceStatus::not_yet : hw::DeviceStatus::timeout;
  }
  hw::Odometry answer = odometry_.latest();
  if (stamp) {
    const hw::DeviceStatus status = odometry_.at(*stamp, answer, interpolate);
    if (status != hw::DeviceStatus::ok) return status;
  }
  odometry = answer;
  const auto& v = answer.velocity;
  odometry.moving = v.vx_m_s != 0.0 || v.vy_m_s != 0.0 || v.omega_rad_s != 0.0;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus TopicBase::stop() noexcept {
  try {
    return publish({});
  } catch (...) {
    return hw::DeviceStatus::fault;
  }
}

}  // namespace activesense::ros
