#include "activesense/ros/task_publisher.hpp"

#include <cmath>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include "activesense/ros/conversions.hpp"
#include "activesense/ros/task_markers.hpp"

namespace activesense::ros {

TaskPublisher::TaskPublisher(::ros::NodeHandle& p, TaskFrames frames, const Eigen::Vector3d& head_in_base_m)
    : frames_(std::move(frames)), head_in_base_m_(head_in_base_m) {
  target_ = p.advertise<geometry_msgs::PointStamped>("target", 10);
  target_covariance_ = p.advertise<geometry_msgs::PoseWithCovarianceStamped>("target_with_covariance", 10);
  tracker_ = p.advertise<diagnostic_msgs::DiagnosticArray>("tracker", 10);
  debug_image_ = p.advertise<sensor_msgs::Image>("debug_image", 2);
  markers_ = p.advertise<visualization_msgs::MarkerArray>("markers", 10);
  phase_ = p.advertise<std_msgs::String>("phase", 1, true);
  report_ = p.advertise<std_msgs::String>("report", 1, true);
  static_tf_.sendTransform(translation_transform(head_in_base_m, to_stamp(::ros::Time::now()), frames_.base,
                                                 frames_.head));
}

void TaskPublisher::begin_run() {
  markers_.publish(clear_markers());
  plan_markers_.markers.clear();
  last_phase_ = task::Phase::failed;
}

void TaskPublisher::publish(const task::FrameRecord& record, const hw::StereoFrame& frame,
                            const Eigen::Matrix3d& covariance, const task::TaskReport& report) {
  const ::ros::Time stamp = to_ros_time(record.stamp);
  if (record.phase != last_phase_) {
    publish_phase(task::to_string(record.phase));
    // The frame that planned the grip (or the training's random movement) starts the circle.
    if (record.phase == task::Phase::circle && std::isfinite(report.planned_action_rad)) {
      std_msgs::Header header;
      header.stamp = stamp;
      header.frame_id = frames_.odom;
      plan_markers_ = grip_plan_markers(
          circle_path(record.odometry, record.position + head_in_base_m_, report.planned_action_rad), header);
    }
    last_phase_ = record.phase;
  }
  if (record.target != task::TargetStatus::not_initialised) {
    geometry_msgs::PointStamped point;
    point.header.stamp = stamp;
    point.header.frame_id = frames_.head;
    point.point.x = record.position.x();
    point.point.y = record.position.y();
    point.point.z = record.position.z();
    target_.publish(point);
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header = point.header;
    pose.pose.pose.position = point.point;
    pose.pose.pose.orientation.w = 1.0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) pose.pose.covariance[std::size_t(6 * r + c)] = covariance(r, c);
    }
    for (int i = 3; i < 6; ++i) pose.pose.covariance[std::size_t(7 * i)] = 1e6;
    target_covariance_.publish(pose);
    tf_.sendTransform(translation_transform(record.position, record.stamp, frames_.head, frames_.target));
    // The plan goes with every frame's markers: an rviz started during the circle shows it too.
    auto markers = target_markers(record.position, covariance, point.header);
    markers.markers.insert(markers.markers.end(), plan_markers_.markers.begin(), plan_markers_.markers.end());
    markers_.publish(markers);
  }
  diagnostic_msgs::DiagnosticArray diagnostics;
  diagnostics.header.stamp = stamp;
  diagnostics.status.push_back(tracker_status(record));
  tracker_.publish(diagnostics);
  if (debug_image_.getNumSubscribers() == 0) return;
  cv::Mat image;
  if (frame.left.channels() == 1) {
    cv::cvtColor(frame.left, image, cv::COLOR_GRAY2BGR);
  } else {
    image = frame.left.clone();
  }
  const double half = 0.5 * record.template_px;
  const cv::Point2d centre(record.image_position[0].x(), record.image_position[0].y());
  cv::rectangle(image, cv::Rect2d(centre.x - half, centre.y - half, 2 * half, 2 * half),
                record.tracking[0] ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 2);
  cv::putText(image, std::string(task::to_string(record.phase)) + "  " + task::to_string(record.target),
              cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 255, 255), 2);
  debug_image_.publish(to_image_message(image, record.stamp, frames_.camera));
}

diagnostic_msgs::DiagnosticStatus TaskPublisher::tracker_status(const task::FrameRecord& record) const {
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "activesense: target tracker";
  status.hardware_id = frames_.head;
  status.level = record.target == task::TargetStatus::lost     ? diagnostic_msgs::DiagnosticStatus::ERROR
                 : record.target == task::TargetStatus::stereo ? diagnostic_msgs::DiagnosticStatus::OK
                                                               : diagnostic_msgs::DiagnosticStatus::WARN;
  status.message = task::to_string(record.target);
  const auto value = [&status](const std::string& key, const std::string& text) {
    diagnostic_msgs::KeyValue entry;
    entry.key = key;
    entry.value = text;
    status.values.push_back(entry);
  };
  value("phase", task::to_string(record.phase));
  value("left_tracking", record.tracking[0] ? "true" : "false");
  value("right_tracking", record.tracking[1] ? "true" : "false");
  value("left_x_px", std::to_string(record.image_position[0].x()));
  value("left_y_px", std::to_string(record.image_position[0].y()));
  value("right_x_px", std::to_string(record.image_position[1].x()));
  value("right_y_px", std::to_string(record.image_position[1].y()));
  value("template_px", std::to_string(record.template_px));
  value("focal_left_px", std::to_string(record.focal_left_px));
  value("focal_right_px", std::to_string(record.focal_right_px));
  value("position_sd_m", std::to_string(record.position_sd_m));
  value("distance_m", std::to_string(record.distance_m));
  return status;
}

void TaskPublisher::publish_phase(const std::string& phase) {
  std_msgs::String message;
  message.data = phase;
  phase_.publish(message);
}

void TaskPublisher::publish_report(const std::string& summary) {
  std_msgs::String message;
  message.data = summary;
  report_.publish(message);
  ROS_INFO("activesense_node: %s", summary.c_str());
}

}  // namespace activesense::ros
