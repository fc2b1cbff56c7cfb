#pragma once
/// \file
/// Joints on ROS topics, shared by the head, the lenses and the gripper: a listener that keeps
/// the recent readings of every joint named in sensor_msgs/JointState messages and answers them
/// at a hw::ReadingTime, and a commander
/// that sends position goals either as trajectory_msgs/JointTrajectory (one point; a
/// joint_trajectory_controller) or as one std_msgs/Float64 per joint (ros_control's position
/// controllers), as the robot's controllers expect.
///
/// Threads: every object here has its own callback queue and serves it when it is called
/// (poll()); no spinner is needed, and none of them is thread-safe.

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/subscriber.h>
#include <sensor_msgs/JointState.h>

#include "activesense/core/time.hpp"
#include "activesense/hw/reading_time.hpp"
#include "activesense/hw/status.hpp"
#include "activesense/ros/stamped_history.hpp"

namespace activesense::ros {

/// One joint's reading. NaN velocity or effort when the message did not carry them.
struct JointSample {
  double position = 0.0;
  double velocity = 0.0;
  double effort = 0.0;
  core::Stamp stamp;
};

/// The samples of joints by name.
using JointHistories = std::map<std::string, StampedHistory<JointSample>>;

/// The samples of `names` (each kept in `joints`) at `when`, in that order: latest(): each
/// joint's newest; at(s): each joint's sample at s, linearly interpolated (position, velocity,
/// effort) between the two around s and stamped s; too_old or not_yet when s is outside a
/// joint's samples; invalid_reading for a position that is not finite.
hw::DeviceStatus joint_samples(const JointHistories& joints, const std::vector<std::string>& names,
                               hw::ReadingTime when, std::vector<JointSample>& samples);

/// Keeps the recent samples (the last `history` of them) of every joint heard on a
/// sensor_msgs/JointState topic (several publishers may each name some joints, as robots' joint
/// state publishers do) and answers them at a hw::ReadingTime (joint_samples()), so that the
/// head's and lenses' readings at a frame's stamp belong to the images even when the task runs
/// behind the topics.
class JointStateListener {
 public:
  /// Subscribes to `topic` (resolved in `node`'s namespace; a leading slash makes it global).
  JointStateListener(const ::ros::NodeHandle& node, const std::string& topic, std::size_t history = 100);
  JointStateListener(const JointStateListener&) = delete;
  JointStateListener& operator=(const JointStateListener&) = delete;

  /// Serves the messages that have arrived, waiting up to `timeout` for the first one when none
  /// is queued.
  void poll(std::chrono::nanoseconds timeout = std::chrono::nanoseconds(0));

  /// The samples of `names` at `when`, in that order (joint_samples()). latest(): waits up to
  /// `timeout` until each has been heard once (timeout otherwise). at(s): waits up to `timeout`
  /// until each has a sample at or after s (not_yet otherwise), then interpolates at s; too_old
  /// when s is older than the samples kept.
  hw::DeviceStatus read(const std::vector<std::string>& names, std::vector<JointSample>& samples,
                        hw::ReadingTime when, std::chrono::nanoseconds timeout);

  /// Messages served, and those ignored as malformed (names and positions of different lengths).
  std::size_t messages() const { return messages_; }
  std::size_t malformed() const { return malformed_; }
  const std::string& topic() const { return topic_; }

 private:
  void on_message(const sensor_msgs::JointState& message);

  ::ros::CallbackQueue queue_;
  ::ros::NodeHandle node_;
  ::ros::Subscriber subscriber_;
  std::string topic_;
  std::size_t history_;
  JointHistories joints_;
  std::size_t messages_ = 0, malformed_ = 0;
};

/// How position goals reach the robot's controllers.
enum class JointCommandMode {
  trajectory,  ///< trajectory_msgs/JointTrajectory on one topic, all joints of a goal in one point
  float64,     ///< std_msgs/Float64 on one topic per joint
};

/// Where the commands go. For `float64`, every joint commanded needs a topic.
struct JointCommandTopics {
  JointCommandMode mode = JointCommandMode::trajectory;
  std::string trajectory_topic = "command";
  std::map<std::string, std::string> float64_topics;  ///< joint name -> topic
};

/// Publishes position goals.
class JointCommander {
 public:
  JointCommander(const ::ros::NodeHandle& node, JointCommandTopics topics);
  JointCommander(const JointCommander&) = delete;
  JointCommander& operator=(const JointCommander&) = delete;

  /// Throws core::InvalidArgument unless every joint of `names` can be commanded.
  void require_joints(const std::vector<std::string>& names) const;

  /// Sends a goal: positions of `names`, to be reached in `duration_s` (the trajectory point's
  /// time_from_start; 0 lets the controller choose; float64 controllers ignore it).
  /// invalid_argument for non-finite values or a joint without a topic; fault when ROS is down.
  hw::DeviceStatus send(const std::vector<std::string>& names, const std::vector<double>& positions,
                        double duration_s = 0.0);

  /// Subscribers connected to the command topic (for float64: the fewest over the joints' topics).
  std::size_t subscribers() const;
  const JointCommandTopics& topics() const { return topics_; }

 private:
  ::ros::NodeHandle node_;
  JointCommandTopics topics_;
  ::ros::Publisher trajectory_;
  std::map<std::string, ::ros::Publisher> float64_;
};

}  // namespace activesense::ros
