// activesense_node: the gripping task (section 2.3, Fig. 6) as a ROS node, on any robot that
// speaks the topics of RobotTopics (a real one, or activesense_sim_bridge). docs/ros.md lists
// every topic, parameter and service.
//
// Services (std_srvs/Trigger): ~start_run (a gripping run; needs ~grip_samples_file),
//   ~start_training (the grip-training session of section 3.1, ~training_trials trials, each rated
//   on ~rate_trial), ~stop. The target is the latest sensor_msgs/RegionOfInterest heard on
//   target_roi (the left image) when a run starts.
// Subscribes: target_roi, ~rate_trial (std_msgs/Int32 0..10: the paper's human judge, e.g.
//   `rostopic pub -1 /activesense_node/rate_trial std_msgs/Int32 7`), and the robot's topics.
// Publishes: ~target (geometry_msgs/PointStamped, head frame), ~target_with_covariance
//   (geometry_msgs/PoseWithCovarianceStamped: the EKF's position covariance; orientation unknown,
//   variance 1e6), TF head -> ~target_frame and base_link -> head (static), ~tracker
//   (diagnostic_msgs/DiagnosticArray: tracker and zoom state), ~debug_image (the left image with
//   the tracked region), ~phase and ~report (std_msgs/String, latched).

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <opencv2/imgproc.hpp>
#include <ros/ros.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "activesense/activesense.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
#include "activesense/ros/bag_recorder.hpp"
#include "activesense/ros/conversions.hpp"
#include "activesense/ros/robot_topics.hpp"

namespace as = activesense;

namespace {

// ---- parameters ---------------------------------------------------------------------------

template <typename Value>
Value param(const ros::NodeHandle& p, const std::string& name, const Value& fallback) {
  Value value;
  return p.getParam(name, value) ? value : fallback;
}

as::ros::CameraTopics camera_topics(const ros::NodeHandle& p, const std::string& side,
                                    const as::ros::CameraTopics& fallback, const std::string& transport) {
  as::ros::CameraTopics topics = fallback;
  topics.image = param(p, side + "_image", fallback.image);
  topics.camera_info = param(p, side + "_camera_info", fallback.camera_info);
  if (transport != "raw" && transport != "compressed") {
    throw as::core::InvalidArgument("~image_transport must be 'raw' or 'compressed', got '" + transport + "'");
  }
  topics.transport = transport == "raw" ? as::ros::ImageTransport::raw : as::ros::ImageTransport::compressed;
  return topics;
}

// ~<group>_command_mode ("trajectory" or "float64"), ~<group>_command_topic, ~<group>_float64_topics
// (a dictionary joint -> topic).
as::ros::JointCommandTopics command_topics(const ros::NodeHandle& p, const std::string& group,
                                           const as::ros::JointCommandTopics& fallback) {
  as::ros::JointCommandTopics topics = fallback;
  const std::string mode = param<std::string>(p, group + "_command_mode", "trajectory");
  if (mode != "trajectory" && mode != "float64") {
    throw as::core::InvalidArgument("~" + group + "_command_mode must be 'trajectory' or 'float64', got '" + mode + "'");
  }
  topics.mode = mode == "trajectory" ? as::ros::JointCommandMode::trajectory : as::ros::JointCommandMode::float64;
  topics.trajectory_topic = param(p, group + "_command_topic", fallback.trajectory_topic);
  topics.float64_topics = param(p, group + "_float64_topics", std::map<std::string, std::string>{});
  return topics;
}

as::geometry::ZoomLensModel<double> lens_model(const ros::NodeHandle& p, const std::string& side) {
  const std::string file = param<std::string>(p, side + "_lens_calibration_file", "");
  if (!file.empty()) return as::geometry::load_lens_calibration(file);
  // Without a calibration file: a parametric lens (by default the simulated robot's).
  const int width = param(p, "image_width_px", 640), height = param(p, "image_height_px", 480);
  const double wide = param(p, "lens_wide_focal_px", 500.0);
  const as::geometry::PinholeIntrinsics<double> k{wide, wide, 0.5 * (width - 1), 0.5 * (height - 1), width, height};
  return as::geometry::ZoomLensModel<double>::parametric(k, param(p, "lens_zoom_ratio", 10.0),
                                                         param(p, "lens_max_position", 1000.0), 11,
                                                         param(p, "lens_sigma_px", 0.5));
}

as::geometry::StereoHead<double> head_model(const ros::NodeHandle& p) {
  as::geometry::HeadJointLimits<double> limits;
  limits.tilt_min_rad = as::core::deg_to_rad(param(p, "tilt_min_deg", as::core::rad_to_deg(limits.tilt_min_rad)));
  limits.tilt_max_rad = as::core::deg_to_rad(param(p, "tilt_max_deg", as::core::rad_to_deg(limits.tilt_max_rad)));
  limits.vergence_min_rad =
      as::core::deg_to_rad(param(p, "vergence_min_deg", as::core::rad_to_deg(limits.vergence_min_rad)));
  limits.vergence_max_rad =
      as::core::deg_to_rad(param(p, "vergence_max_deg", as::core::rad_to_deg(limits.vergence_max_rad)));
  return as::geometry::StereoHead<double>(param(p, "head_baseline_m", 0.30), limits);
}

as::task::GrippingTaskParameters task_parameters(const ros::NodeHandle& p) {
  as::task::GrippingTaskParameters t;
  t.head_in_base_m = {param(p, "head_in_base_x_m", t.head_in_base_m.x()), param(p, "head_in_base_y_m", t.head_in_base_m.y()),
                      param(p, "head_in_base_z_m", t.head_in_base_m.z())};
  t.object_radius_m = param(p, "object_radius_m", t.object_radius_m);
  t.classification_distance_m = param(p, "classification_distance_m", t.classification_distance_m);
  t.classifier_focal_px = param(p, "classifier_focal_px", t.classifier_focal_px);
  t.grip_surface_x_m = param(p, "grip_surface_x_m", t.grip_surface_x_m);
  t.zoom_planning = param(p, "zoom_planning", t.zoom_planning);
  t.fixed_focal_px = param(p, "fixed_focal_px", t.fixed_focal_px);
  t.max_speed_m_s = param(p, "max_speed_m_s", t.max_speed_m_s);
  t.max_omega_rad_s = as::core::deg_to_rad(param(p, "max_omega_deg_s", as::core::rad_to_deg(t.max_omega_rad_s)));
  t.phase_timeout_s = param(p, "phase_timeout_s", t.phase_timeout_s);
  t.measure_pause_s = param(p, "measure_pause_s", t.measure_pause_s);
  t.device_timeout = std::chrono::nanoseconds(std::llround(param(p, "device_timeout_s", 1.0) * 1e9));
  return t;
}

// ---- the node -----------------------------------------------------------------------------

class TaskNode {
 public:
  TaskNode(ros::NodeHandle& node, ros::NodeHandle& p)
      : node_(node), private_(p), parameters_(task_parameters(p)) {
    const std::string transport = param<std::string>(p, "image_transport", "raw");
    topics_.left_camera = camera_topics(p, "left", topics_.left_camera, transport);
    topics_.right_camera = camera_topics(p, "right", topics_.right_camera, transport);
    topics_.joint_states = param(p, "joint_states", topics_.joint_states);
    topics_.head_commands = command_topics(p, "head", topics_.head_commands);
    topics_.lens_commands = command_topics(p, "lens", topics_.lens_commands);
    topics_.gripper_commands = command_topics(p, "gripper", topics_.gripper_commands);
    topics_.base.cmd_vel = param(p, "cmd_vel", topics_.base.cmd_vel);
    topics_.base.odometry = param(p, "odom", topics_.base.odometry);
    head_frame_ = param<std::string>(p, "head_frame", "activesense_head");
    base_frame_ = param<std::string>(p, "base_frame", "base_link");
    target_frame_ = param<std::string>(p, "target_frame", "activesense_target");
    training_trials_ = param(p, "training_trials", 30);
    samples_file_ = param<std::string>(p, "grip_samples_file", "");
    record_bag_ = param<std::string>(p, "record_bag", "");

    const std::string classifier_file = param<std::string>(p, "classifier_file", "");
    if (classifier_file.empty()) throw as::core::InvalidArgument("~classifier_file must name a trained classifier");
    classifier_.load(classifier_file);
    if (!samples_file_.empty() && std::filesystem::exists(samples_file_)) {
      learner_ = as::grip::load_learner<double>(samples_file_);
    }

    const auto slop = std::chrono::nanoseconds(std::llround(param(p, "stereo_slop_s", 0.005) * 1e9));
    cameras_ = std::make_unique<as::ros::StereoTopicCameras>(node, topics_.left_camera, topics_.right_camera, slop,
                                                             std::size_t(param(p, "queue_size", 1)));
    joints_ = std::make_unique<as::ros::JointStateListener>(node, topics_.joint_states);

    head_commander_ = std::make_unique<as::ros::JointCommander>(node, topics_.head_commands);
    lens_commander_ = std::make_unique<as::ros::JointCommander>(node, topics_.lens_commands);
    gripper_commander_ = std::make_unique<as::ros::JointCommander>(node, topics_.gripper_commands);
    head_ = std::make_unique<as::ros::TopicHead>(head_model(p), *joints_, *head_commander_, topics_.head_joints);
    left_lens_ = std::make_unique<as::ros::TopicLens>(lens_model(p, "left"), *joints_, *lens_commander_,
                                                      topics_.zoom_left_joint);
    right_lens_ = std::make_unique<as::ros::TopicLens>(lens_model(p, "right"), *joints_, *lens_commander_,
                                                       topics_.zoom_right_joint);
    base_ = std::make_unique<as::ros::TopicBase>(node, topics_.base);
    gripper_ = std::make_unique<as::ros::TopicGripper>(*joints_, *gripper_commander_, topics_.gripper);
    rig_ = std::make_unique<as::hw::StereoRig>(cameras_->left(), cameras_->right(), *left_lens_, *right_lens_, *head_,
                                               std::max(slop, std::chrono::nanoseconds(1)));
    for (as::hw::Device* device : std::initializer_list<as::hw::Device*>{
             &cameras_->left(), &cameras_->right(), left_lens_.get(), right_lens_.get(), head_.get(), base_.get(),
             gripper_.get()}) {
      const auto status = as::hw::bring_up(*device);
      if (status != as::hw::DeviceStatus::ok) {
        throw std::runtime_error(std::string("bringing up a device: ") + as::hw::to_string(status));
      }
    }

    target_ = p.advertise<geometry_msgs::PointStamped>("target", 10);
    target_covariance_ = p.advertise<geometry_msgs::PoseWithCovarianceStamped>("target_with_covariance", 10);
    tracker_ = p.advertise<diagnostic_msgs::DiagnosticArray>("tracker", 10);
    debug_image_ = p.advertise<sensor_msgs::Image>("debug_image", 2);
    phase_ = p.advertise<std_msgs::String>("phase", 1, true);
    report_ = p.advertise<std_msgs::String>("report", 1, true);
    services_.push_back(p.advertiseService("start_run", &TaskNode::on_start_run, this));
    services_.push_back(p.advertiseService("start_training", &TaskNode::on_start_training, this));
    services_.push_back(p.advertiseService("stop", &TaskNode::on_stop, this));
    subscriptions_.push_back(node.subscribe("target_roi", 2, &TaskNode::on_roi, this));
    subscriptions_.push_back(p.subscribe("rate_trial", 2, &TaskNode::on_rating, this));

    static_tf_.sendTransform(as::ros::translation_transform(parameters_.head_in_base_m,
                                                            as::ros::to_stamp(ros::Time::now()), base_frame_,
                                                            head_frame_));
    publish_phase("idle");

    const std::string autostart = param<std::string>(p, "autostart", "");
    if (autostart == "run" && !learner_) {
      throw as::core::InvalidArgument("~autostart 'run' needs a grip planner: ~grip_samples_file must name one");
    }
    if (autostart == "run" || autostart == "training") {
      pending_ = autostart;
    } else if (!autostart.empty()) {
      throw as::core::InvalidArgument("~autostart must be '', 'run' or 'training', got '" + autostart + "'");
    }
  }

  // The main loop: waits for a start, runs the task frame by frame, publishes.
  void spin() {
    while (ros::ok()) {
      std::string request;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::milliseconds(100));
        if (pending_.empty() || (!roi_ && !wait_for_roi(lock))) continue;
        request = pending_;
        pending_.clear();
        busy_ = true;
      }
      try {
        run(request == "training");
      } catch (const std::exception& error) {  // a task that cannot start, a bag that cannot be written
        base_->stop();
        publish_report(std::string("failed: ") + error.what());
        publish_phase("failed");
      }
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
    }
  }

 private:
  // Waits up to 10 s for a target region (for ~autostart); the lock is held on return.
  bool wait_for_roi(std::unique_lock<std::mutex>& lock) {
    return wake_.wait_for(lock, std::chrono::seconds(10), [this] { return roi_.has_value() || !ros::ok(); }) &&
           roi_.has_value();
  }

  void run(bool training) {
    stop_requested_ = false;
    auto parameters = parameters_;
    if (training) parameters.training_trials = training_trials_;
    std::optional<as::grip::GripPolicy<double>> policy;
    if (!training) policy = learner_->policy();
    cv::Rect2d roi;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      roi = *roi_;
    }
    const as::task::TaskDevices devices{*rig_, *base_, *gripper_};
    as::task::GrippingTask task(devices, classifier_, policy,
                                [roi](const as::hw::StereoFrame&) -> std::optional<cv::Rect2d> { return roi; },
                                parameters);
    if (training) {
      task.set_training([this, &task] { return judge(task); }, std::uint64_t(param(private_, "seed", 1)));
    }
    std::unique_ptr<as::ros::BagRecorder> recorder;
    if (!record_bag_.empty()) recorder = std::make_unique<as::ros::BagRecorder>(record_bag_, topics_);
    task.on_frame = [&](const as::task::FrameRecord& record, const as::hw::StereoFrame& frame) {
      publish(task, record, frame);
      if (recorder) {
        try {
          recorder->write(frame);
          recorder->write(as::hw::Odometry{record.odometry, {}, false, record.stamp});
        } catch (const std::exception& error) {  // the run goes on; the recording stops
          ROS_ERROR("activesense_node: recording stopped: %s", error.what());
          recorder.reset();
        }
      }
    };
    ROS_INFO("activesense_node: %s started", training ? "grip training" : "gripping run");
    while (ros::ok() && !stop_requested_ && task.step()) {
    }
    base_->stop();
    const auto& report = task.report();
    std::string summary = report.success ? "success" : "failed: " + (stop_requested_ ? std::string("stopped") : report.failure);
    summary += "; frames " + std::to_string(report.frames) + ", last phase " + as::task::to_string(report.last_phase);
    if (training && !report.training.empty()) {
      as::grip::LearnerParameters<double> lp;
      lp.cost.weight = 0.1;
      as::grip::MonteCarloLearner<double> learner(lp);
      for (const auto& step : report.training) learner.add_episode({step});
      learner_ = learner;
      if (!samples_file_.empty()) as::grip::save_learner(learner, samples_file_);
      summary += "; " + std::to_string(report.training.size()) + " trials learnt";
    }
    publish_report(summary);
    publish_phase(report.success ? "done" : "failed");
  }

  void publish_report(const std::string& summary) {
    std_msgs::String message;
    message.data = summary;
    report_.publish(message);
    ROS_INFO("activesense_node: %s", summary.c_str());
  }

  // The paper's human judge: waits for a rating on ~rate_trial.
  std::optional<int> judge(const as::task::GrippingTask& task) {
    ROS_INFO("activesense_node: trial %zu done; rate it 0..10: rostopic pub -1 %s std_msgs/Int32 <rating>",
             task.report().training.size() + 1, subscriptions_.back().getTopic().c_str());
    std::unique_lock<std::mutex> lock(mutex_);
    rating_.reset();
    wake_.wait(lock, [this] { return rating_.has_value() || stop_requested_ || !ros::ok(); });
    if (!rating_) return std::nullopt;
    return *rating_;
  }

  void publish(const as::task::GrippingTask& task, const as::task::FrameRecord& record,
               const as::hw::StereoFrame& frame) {
    if (record.phase != last_phase_) {
      publish_phase(as::task::to_string(record.phase));
      last_phase_ = record.phase;
    }
    const ros::Time stamp = as::ros::to_ros_time(record.stamp);
    if (record.target != as::task::TargetStatus::not_initialised) {
      geometry_msgs::PointStamped point;
      point.header.stamp = stamp;
      point.header.frame_id = head_frame_;
      point.point.x = record.position.x();
      point.point.y = record.position.y();
      point.point.z = record.position.z();
      target_.publish(point);
      geometry_msgs::PoseWithCovarianceStamped pose;
      pose.header = point.header;
      pose.pose.pose.position = point.point;
      pose.pose.pose.orientation.w = 1.0;
      const Eigen::Matrix3d covariance = task.tracker().filter().covariance().topLeftCorner<3, 3>();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pose.pose.covariance[std::size_t(6 * r + c)] = covariance(r, c);
      }
      for (int i = 3; i < 6; ++i) pose.pose.covariance[std::size_t(7 * i)] = 1e6;
      target_covariance_.publish(pose);
      tf_.sendTransform(as::ros::translation_transform(record.position, record.stamp, head_frame_, target_frame_));
    }
    diagnostic_msgs::DiagnosticArray diagnostics;
    diagnostics.header.stamp = stamp;
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "activesense: target tracker";
    status.hardware_id = head_frame_;
    status.level = record.target == as::task::TargetStatus::lost         ? diagnostic_msgs::DiagnosticStatus::ERROR
                   : record.target == as::task::TargetStatus::stereo     ? diagnostic_msgs::DiagnosticStatus::OK
                                                                         : diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = as::task::to_string(record.target);
    const auto value = [&status](const std::string& key, const std::string& text) {
      diagnostic_msgs::KeyValue entry;
      entry.key = key;
      entry.value = text;
      status.values.push_back(entry);
    };
    value("phase", as::task::to_string(record.phase));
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
    diagnostics.status.push_back(status);
    tracker_.publish(diagnostics);
    if (debug_image_.getNumSubscribers() > 0) {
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
      cv::putText(image, std::string(as::task::to_string(record.phase)) + "  " + as::task::to_string(record.target),
                  cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 255, 255), 2);
      debug_image_.publish(as::ros::to_image_message(image, record.stamp, "left_camera"));
    }
  }

  void publish_phase(const std::string& phase) {
    std_msgs::String message;
    message.data = phase;
    phase_.publish(message);
  }

  bool start(const std::string& request, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (request == "run" && !learner_) {
      response.success = false;
      response.message = "no grip planner: call ~start_training first or set ~grip_samples_file";
    } else if (!roi_) {
      response.success = false;
      response.message = "no target selected: publish a sensor_msgs/RegionOfInterest on " +
                         subscriptions_.front().getTopic();
    } else if (!pending_.empty() || busy_) {
      response.success = false;
      response.message = "a run is already started";
    } else {
      pending_ = request;
      response.success = true;
      response.message = request + " started";
      wake_.notify_all();
    }
    return true;
  }
  bool on_start_run(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) { return start("run", response); }
  bool on_start_training(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    return start("training", response);
  }
  bool on_stop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
    pending_.clear();
    wake_.notify_all();
    response.success = true;
    response.message = "stopping";
    return true;
  }
  void on_roi(const sensor_msgs::RegionOfInterest& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (message.width < 8 || message.height < 8) return;
    roi_ = cv::Rect2d(message.x_offset, message.y_offset, message.width, message.height);
    wake_.notify_all();
  }
  void on_rating(const std_msgs::Int32& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (message.data < 0 || message.data > 10) {
      ROS_WARN("activesense_node: a rating must be 0..10, got %d", message.data);
      return;
    }
    rating_ = message.data;
    wake_.notify_all();
  }

  ros::NodeHandle node_, private_;
  as::task::GrippingTaskParameters parameters_;
  as::ros::RobotTopics topics_;
  std::string head_frame_, base_frame_, target_frame_, samples_file_, record_bag_;
  int training_trials_ = 30;
  as::classify::WaveletPoseClassifier classifier_;
  std::optional<as::grip::MonteCarloLearner<double>> learner_;
  std::unique_ptr<as::ros::StereoTopicCameras> cameras_;
  std::unique_ptr<as::ros::JointStateListener> joints_;
  std::unique_ptr<as::ros::JointCommander> head_commander_, lens_commander_, gripper_commander_;
  std::unique_ptr<as::ros::TopicHead> head_;
  std::unique_ptr<as::ros::TopicLens> left_lens_, right_lens_;
  std::unique_ptr<as::ros::TopicBase> base_;
  std::unique_ptr<as::ros::TopicGripper> gripper_;
  std::unique_ptr<as::hw::StereoRig> rig_;
  ros::Publisher target_, target_covariance_, tracker_, debug_image_, phase_, report_;
  std::vector<ros::ServiceServer> services_;
  std::vector<ros::Subscriber> subscriptions_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  as::task::Phase last_phase_ = as::task::Phase::failed;

  std::mutex mutex_;  // guards the requests, the region and the rating (service threads)
  std::condition_variable wake_;
  std::string pending_;
  bool busy_ = false;
  std::atomic<bool> stop_requested_{false};
  std::optional<cv::Rect2d> roi_;
  std::optional<int> rating_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "activesense_node");
  ros::NodeHandle node, private_node("~");
  try {
    TaskNode task(node, private_node);
    ros::AsyncSpinner spinner(1);  // services, the target region and ratings; devices serve their own queues
    spinner.start();
    task.spin();
  } catch (const std::exception& error) {
    ROS_FATAL("activesense_node: %s", error.what());
    return 1;
  }
  return 0;
}
