#pragma once
/// \file
/// What the gripping task shows of itself on ROS, frame by frame (docs/ros.md): the target's
/// position (PointStamped) and with its covariance (PoseWithCovarianceStamped: orientation
/// unknown, variance 1e6), TF head -> target and the static base -> head, the tracker's state
/// (DiagnosticArray), a debug image (the left image with the tracked region, only while
/// someone subscribes), markers for rviz (task_markers.hpp: the target's covariance ellipsoid,
/// the planned circle and approach), the phase and the run's report (String, latched).

#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "activesense/hw/stereo_rig.hpp"
#include "activesense/task/task_report.hpp"

namespace activesense::ros {

/// The TF frames the publisher names.
struct TaskFrames {
  std::string head = "activesense_head";
  std::string base = "base_link";
  std::string target = "activesense_target";
  std::string camera = "left_camera_optical_frame";  ///< the debug image's (head_description.hpp)
  std::string odom = "odom";                         ///< the planned circle's
};

/// Publishes on the node's private topics target, target_with_covariance, tracker,
/// debug_image, markers, phase and report. Not thread-safe.
class TaskPublisher {
 public:
  TaskPublisher(::ros::NodeHandle& private_node, TaskFrames frames, const Eigen::Vector3d& head_in_base_m);

  /// A run starts: the markers of the last one are cleared.
  void begin_run();
  /// One frame's record, with the filter's position covariance (head frame) and the run's report
  /// so far (its planned action, drawn when the circle starts).
  void publish(const task::FrameRecord& record, const hw::StereoFrame& frame, const Eigen::Matrix3d& covariance,
               const task::TaskReport& report);
  void publish_phase(const std::string& phase);
  void publish_report(const std::string& summary);

 private:
  diagnostic_msgs::DiagnosticStatus tracker_status(const task::FrameRecord& record) const;

  TaskFrames frames_;
  Eigen::Vector3d head_in_base_m_;
  ::ros::Publisher target_, target_covariance_, tracker_, debug_image_, markers_, phase_, report_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  visualization_msgs::MarkerArray plan_markers_;  // the run's planned circle and approach, once planned
  task::Phase last_phase_ = task::Phase::failed;
};

}  // namespace activesense::ros
