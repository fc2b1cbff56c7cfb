#include "activesense/ros/topic_base.hpp"

#include <algorithm>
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
  relative_goal_.reset();
  return publish(velocity);
}

hw::DeviceStatus TopicBase::move_relative(const hw::Pose2& displacement, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  if (!displacement.all_finite()) return hw::DeviceStatus::invalid_argument;
  hw::Odometry heard;
  const hw::DeviceStatus status = read_odometry(heard, hw::ReadingTime::latest(), timeout);
  if (status != hw::DeviceStatus::ok) return status;
  const hw::Odometry& now = odometry_.latest();  // the displacement starts from where the base is
  const double c = std::cos(now.pose.yaw_rad), s = std::sin(now.pose.yaw_rad);
  relative_goal_ = hw::Pose2{now.pose.x_m + c * displacement.x_m - s * displacement.y_m,
                             now.pose.y_m + s * displacement.x_m + c * displacement.y_m,
                             core::wrap_pi(now.pose.yaw_rad + displacement.yaw_rad)};
  hw::Odometry started;
  return read_odometry(started, hw::ReadingTime::latest(), timeout);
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
  odometry.moving = false;
  if (relative_goal_) {
    // The remaining displacement in the base frame (by the latest odometry), closed proportionally.
    const hw::Pose2& pose = odometry_.latest().pose;
    const double dx = relative_goal_->x_m - pose.x_m, dy = relative_goal_->y_m - pose.y_m;
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double ex = c * dx + s * dy, ey = -s * dx + c * dy;
    const double eyaw = core::wrap_pi(relative_goal_->yaw_rad - pose.yaw_rad);
    if (std::hypot(ex, ey) <= topics_.position_tolerance_m && std::abs(eyaw) <= topics_.yaw_tolerance_rad) {
      relative_goal_.reset();
      return publish({});
    }
    double vx = topics_.gain_per_s * ex, vy = topics_.gain_per_s * ey;
    const double speed = std::hypot(vx, vy);
    if (speed > topics_.max_speed_m_s) {
      vx *= topics_.max_speed_m_s / speed;
      vy *= topics_.max_speed_m_s / speed;
    }
    const double omega = std::clamp(topics_.gain_per_s * eyaw, -topics_.max_omega_rad_s, topics_.max_omega_rad_s);
    odometry.moving = true;
    return publish({vx, vy, omega});
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus TopicBase::stop() noexcept {
  relative_goal_.reset();
  try {
    return publish({});
  } catch (...) {
    return hw::DeviceStatus::fault;
  }
}

}  // namespace activesense::ros
