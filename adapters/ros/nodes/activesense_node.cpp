// activesense_node: the gripping task (section 2.3, Fig. 6) as a ROS node, on any robot that
// speaks the topics of RobotTopics (a real one, or activesense_sim_bridge). docs/ros.md lists
// every topic, parameter and service. The robot is a TopicRobot, what the task shows of itself
// a TaskPublisher; this file holds the services and the runs.
//
// Services (std_srvs/Trigger): ~start_run (a gripping run; needs ~grip_samples_file),
//   ~start_training (the grip-training session of section 3.1, ~training_trials trials, each rated
//   on ~rate_trial), ~stop. The target is the latest sensor_msgs/RegionOfInterest heard on
//   target_roi (the left image) when a run starts.
// Subscribes: target_roi, ~rate_trial (std_msgs/Int32 0..10: the paper's human judge, e.g.
//   `rostopic pub -1 /activesense_node/rate_trial std_msgs/Int32 7`), and the robot's topics.
// Publishes: see task_publisher.hpp.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <std_msgs/Int32.h>
#include <std_srvs/Trigger.h>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/grip/sample_file.hpp"
#include "activesense/grip/trial_learning.hpp"
#include "activesense/ros/bag_recorder.hpp"
#include "activesense/ros/node_parameters.hpp"
#include "activesense/ros/task_publisher.hpp"
#include "activesense/ros/topic_robot.hpp"

namespace as = activesense;

namespace {

class TaskNode {
 public:
  TaskNode(ros::NodeHandle& node, ros::NodeHandle& p)
      : parameters_(as::ros::task_parameters(p)), robot_(node, as::ros::robot_configuration(p)),
        publisher_(p, frames(p), parameters_.head_in_base_m) {
    training_trials_ = p.param("training_trials", 30);
    seed_ = std::uint64_t(p.param("seed", 1));
    samples_file_ = p.param<std::string>("grip_samples_file", "");
    record_bag_ = p.param<std::string>("record_bag", "");
    const double startup_timeout_s = p.param("startup_timeout_s", 30.0);
    if (!(startup_timeout_s > 0.0 && startup_timeout_s <= 3600.0)) {
      throw as::core::InvalidArgument("~startup_timeout_s must be in (0, 3600] s, got " + std::to_string(startup_timeout_s));
    }
    startup_timeout_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(startup_timeout_s));
    const std::string classifier_file = p.param<std::string>("classifier_file", "");
    if (classifier_file.empty()) throw as::core::InvalidArgument("~classifier_file must name a trained classifier");
    classifier_.load(classifier_file);
    if (!samples_file_.empty() && std::filesystem::exists(samples_file_)) {
      learner_ = as::grip::load_learner<double>(samples_file_);
    }
    services_.push_back(p.advertiseService("start_run", &TaskNode::on_start_run, this));
    services_.push_back(p.advertiseService("start_training", &TaskNode::on_start_training, this));
    services_.push_back(p.advertiseService("stop", &TaskNode::on_stop, this));
    roi_topic_ = node.subscribe("target_roi", 2, &TaskNode::on_roi, this);
    rating_topic_ = p.subscribe("rate_trial", 2, &TaskNode::on_rating, this);
    publisher_.publish_phase("idle");

    const std::string autostart = p.param<std::string>("autostart", "");
    if (autostart == "run" && !learner_) {
      throw as::core::InvalidArgument("~autostart 'run' needs a grip planner: ~grip_samples_file must name one");
    }
    if (autostart != "" && autostart != "run" && autostart != "training") {
      throw as::core::InvalidArgument("~autostart must be '', 'run' or 'training', got '" + autostart + "'");
    }
    pending_ = autostart;
  }

  // The main loop: waits for a start, runs the task frame by frame.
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
        // The robot's topics may still be connecting (the node started with or before its
        // drivers): a run starts once a frame and its readings arrive.
        std::string device;
        const auto ready = robot_.wait_until_delivering(startup_timeout_, device);
        if (ready != as::hw::DeviceStatus::ok) {
          throw std::runtime_error("the robot did not deliver a frame with its readings within " +
                                   std::to_string(std::chrono::duration<double>(startup_timeout_).count()) +
                                   " s (~startup_timeout_s): " + device + ": " + as::hw::to_string(ready));
        }
        run(request == "training");
      } catch (const std::exception& error) {  // a task that cannot start, a bag that cannot be written
        robot_.base().stop();
        publisher_.publish_report(std::string("failed: ") + error.what());
        publisher_.publish_phase("failed");
      }
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
    }
  }

 private:
  static as::ros::TaskFrames frames(const ros::NodeHandle& p) {
    as::ros::TaskFrames f;
    f.head = p.param("head_frame", f.head);
    f.base = p.param("base_frame", f.base);
    f.target = p.param("target_frame", f.target);
    f.camera = p.param("camera_frame", f.camera);
    f.odom = p.param("odom_frame", f.odom);
    return f;
  }

  // Waits up to 10 s for a target region (for ~autostart); the lock is held on return.
  bool wait_for_roi(std::unique_lock<std::mutex>& lock) {
    return wake_.wait_for(lock, std::chrono::seconds(10), [this] { return roi_.has_value() || !ros::ok(); }) &&
           roi_.has_value();
  }

  as::task::GrippingTask make_task(bool training) {
    std::lock_guard<std::mutex> lock(mutex_);
    const as::task::TargetSelector selector = [roi = *roi_](const as::hw::StereoFrame&) {
      return std::optional<cv::Rect2d>(roi);
    };
    const as::task::TaskDevices devices{robot_.rig(), robot_.base(), robot_.gripper()};
    if (!training) return as::task::GrippingTask(devices, classifier_, learner_->policy(), selector, parameters_);
    as::task::TrainingSession session(training_trials_, [this](int trial) { return judge(trial); }, seed_);
    return as::task::GrippingTask(devices, classifier_, std::move(session), selector, parameters_);
  }

  void run(bool training) {
    stop_requested_ = false;
    asked_trial_ = 0;
    as::task::GrippingTask task = make_task(training);
    std::unique_ptr<as::ros::BagRecorder> recorder;
    if (!record_bag_.empty()) recorder = std::make_unique<as::ros::BagRecorder>(record_bag_, robot_.topics());
    task.on_frame = [&](const as::task::FrameRecord& record, const as::hw::StereoFrame& frame) {
      publisher_.publish(record, frame, task.tracker().filter().covariance().topLeftCorner<3, 3>(), task.report());
      if (!recorder) return;
      try {
        recorder->write(frame);
        recorder->write(as::hw::Odometry{record.odometry, {}, false, record.stamp});
      } catch (const std::exception& error) {  // the run goes on; the recording stops
        ROS_ERROR("activesense_node: recording stopped: %s", error.what());
        recorder.reset();
      }
    };
    publisher_.begin_run();
    ROS_INFO("activesense_node: %s started", training ? "grip training" : "gripping run");
    while (ros::ok() && !stop_requested_ && task.step()) {
    }
    robot_.base().stop();
    const auto& report = task.report();
    std::string summary =
        report.success ? "success" : "failed: " + (stop_requested_ ? std::string("stopped") : report.failure_message());
    summary += "; frames " + std::to_string(report.frames) + ", last phase " + as::task::to_string(report.last_phase);
    if (training && !report.training.empty()) {
      learner_ = as::grip::learn_from_trials(report.training);
      if (!samples_file_.empty()) as::grip::save_learner(*learner_, samples_file_);
      summary += "; " + std::to_string(report.training.size()) + " trials learnt";
    }
    publisher_.publish_report(summary);
    publisher_.publish_phase(report.success ? "done" : "failed");
  }

  // The paper's human judge on ~rate_trial: asked once per trial; until the rating arrives the
  // task goes on stepping (the robot stands and keeps the target tracked, the node publishes).
  as::task::JudgeAnswer judge(int trial) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (trial != asked_trial_) {
      asked_trial_ = trial;
      rating_.reset();  // a rating sent before the request is not this trial's
      ROS_INFO("activesense_node: trial %d done; rate it 0..10: rostopic pub -1 %s std_msgs/Int32 <rating>", trial,
               rating_topic_.getTopic().c_str());
    }
    if (stop_requested_ || !ros::ok()) return as::task::JudgeAnswer::stopped();
    if (!rating_) return as::task::JudgeAnswer::pending();
    const int rating = *rating_;
    rating_.reset();
    return as::task::JudgeAnswer::rated(rating);
  }

  bool start(const std::string& request, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    response.success = false;
    if (request == "run" && !learner_) {
      response.message = "no grip planner: call ~start_training first or set ~grip_samples_file";
    } else if (!roi_) {
      response.message = "no target selected: publish a sensor_msgs/RegionOfInterest on " + roi_topic_.getTopic();
    } else if (!pending_.empty() || busy_) {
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

  as::task::GrippingTaskParameters parameters_;
  as::ros::TopicRobot robot_;
  std::chrono::nanoseconds startup_timeout_{};
  as::ros::TaskPublisher publisher_;
  std::string samples_file_, record_bag_;
  int training_trials_ = 30, asked_trial_ = 0;
  std::uint64_t seed_ = 1;
  as::classify::WaveletPoseClassifier classifier_;
  std::optional<as::grip::MonteCarloLearner<double>> learner_;
  std::vector<ros::ServiceServer> services_;
  ros::Subscriber roi_topic_, rating_topic_;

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
