#include "activesense/ros/joint_topics.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "activesense/core/check.hpp"
#include "activesense/ros/callback_wait.hpp"
#include "activesense/ros/conversions.hpp"

namespace activesense::ros {

JointStateListener::JointStateListener(const ::ros::NodeHandle& node, const std::string& topic, std::size_t history)
    : node_(node), history_(history) {
  core::require(history_ >= 1, "history", history_, "must be at least 1");
  node_.setCallbackQueue(&queue_);
  subscriber_ = node_.subscribe(topic, 10, &JointStateListener::on_message, this);
  topic_ = subscriber_.getTopic();
}

void JointStateListener::poll(std::chrono::nanoseconds timeout) {
  queue_.callAvailable(::ros::WallDuration(std::chrono::duration<double>(timeout).count()));
}

void JointStateListener::on_message(const sensor_msgs::JointState& message) {
  const std::size_t n = message.name.size();
  if (message.position.size() != n || (!message.velocity.empty() && message.velocity.size() != n) ||
      (!message.effort.empty() && message.effort.size() != n)) {
    ++malformed_;
    return;
  }
  ++messages_;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const JointSample sample{message.position[i], message.velocity.empty() ? nan : message.velocity[i],
                             message.effort.empty() ? nan : message.effort[i], to_stamp(message.header.stamp)};
    joints_.try_emplace(message.name[i], history_).first->second.insert(sample.stamp, sample);
  }
}

hw::DeviceStatus joint_samples(const JointHistories& joints, const std::vector<std::string>& names,
                               hw::ReadingTime when, std::vector<JointSample>& samples) {
  const auto interpolate = [](const JointSample& a, const JointSample& b, double f, core::Stamp stamp) {
    return JointSample{a.position + f * (b.position - a.position), a.velocity + f * (b.velocity - a.velocity),
                       a.effort + f * (b.effort - a.effort), stamp};
  };
  samples.clear();
  for (const auto& name : names) {
    const StampedHistory<JointSample>& kept = joints.at(name);
    JointSample sample = kept.latest();
    if (when.stamp()) {
      const hw::DeviceStatus status = kept.at(*when.stamp(), sample, interpolate);
      if (status != hw::DeviceStatus::ok) return status;
    }
    if (!std::isfinite(sample.position)) return hw::DeviceStatus::invalid_reading;
    samples.push_back(sample);
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus JointStateListener::read(const std::vector<std::string>& names, std::vector<JointSample>& samples,
                                          hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  // Every joint heard and, for a stamp, heard at or after it.
  const auto heard = [&] {
    for (const auto& name : names) {
      const auto found = joints_.find(name);
      if (found == joints_.end() || (when.stamp() && found->second.latest_stamp() < *when.stamp())) return false;
    }
    return true;
  };
  if (!serve_until(queue_, std::chrono::steady_clock::now() + timeout, heard)) {
    return when.stamp() ? hw::DeviceStatus::not_yet : hw::DeviceStatus::timeout;
  }
  return joint_samples(joints_, names, when, samples);
}

JointCommander::JointCommander(const ::ros::NodeHandle& node, JointCommandTopics topics)
    : node_(node), topics_(std::move(topics)) {
  if (topics_.mode == JointCommandMode::trajectory) {
    trajectory_ = node_.advertise<trajectory_msgs::JointTrajectory>(topics_.trajectory_topic, 10);
  } else {
    for (const auto& [joint, topic] : topics_.float64_topics) {
      float64_[joint] = node_.advertise<std_msgs::Float64>(topic, 10);
    }
  }
}

void JointCommander::require_joints(const std::vector<std::string>& names) const {
  if (topics_.mode == JointCommandMode::trajectory) return;
  for (const auto& name : names) {
    core::require(float64_.count(name) == 1, "float64 command topic of joint '" + name + "'", 0, "must be given");
  }
}

hw::DeviceStatus JointCommander::send(const std::vector<std::string>& names, const std::vector<double>& positions,
                                      double duration_s) {
  if (names.size() != positions.size() || !std::isfinite(duration_s) || duration_s < 0.0) {
    return hw::DeviceStatus::invalid_argument;
  }
  for (const double position : positions) {
    if (!std::isfinite(position)) return hw::DeviceStatus::invalid_argument;
  }
  if (!::ros::ok()) return hw::DeviceStatus::fault;
  if (topics_.mode == JointCommandMode::trajectory) {
    trajectory_msgs::JointTrajectory message;
    message.header.stamp = ::ros::Time(0);  // start now
    message.joint_names = names;
    trajectory_msgs::JointTrajectoryPoint point;
    point.positions = positions;
    point.time_from_start = ::ros::Duration(duration_s);
    message.points.push_back(point);
    trajectory_.publish(message);
    return hw::DeviceStatus::ok;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (float64_.count(names[i]) == 0) return hw::DeviceStatus::invalid_argument;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    std_msgs::Float64 message;
    message.data = positions[i];
    float64_.at(names[i]).publish(message);
  }
  return hw::DeviceStatus::ok;
}

std::size_t JointCommander::subscribers() const {
  if (topics_.mode == JointCommandMode::trajectory) return trajectory_.getNumSubscribers();
  std::size_t least = float64_.empty() ? 0 : std::numeric_limits<std::size_t>::max();
  for (const auto& entry : float64_) least = std::min<std::size_t>(least, entry.second.getNumSubscribers());
  return least;
}

}  // namespace activesense::ros
