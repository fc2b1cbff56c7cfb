// The whole graph of sim.launch on the test's own master: roslaunch starts the simulated robot
// (activesense_sim_bridge), the gripping task (activesense_node) and robot_state_publisher with
// the head's URDF; the node's published estimate of the target must converge on the simulator's
// ground truth, TF must place the images' optical frames as geometry::StereoHead does at the
// published joint states, the node's markers must show the target; ~stop and Ctrl-C end
// everything, and no process of the launch is left behind; drivers that go silent mid-run fail
// the run, and the node stays up.
#include <catch2/catch.hpp>

#include <csignal>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <thread>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/grip/sample_file.hpp"
#include "activesense/ros/bag_replay.hpp"
#include "activesense/ros/robot_topics.hpp"
#include "activesense/sim/turntable_training.hpp"
#include "support/ros_graph.hpp"

namespace as = activesense;
namespace fs = std::filesystem;

namespace {

// Models for the node: the classifier trained on the turntable every 30 degrees (enough for a
// run that is stopped before it classifies), and a grip learner of three rated trials.
fs::path write_models(const fs::path& folder) {
  fs::create_directories(folder);
  const as::sim::WorldParameters world;
  as::classify::WaveletPoseClassifier classifier;
  as::sim::TurntableTraining training;
  training.step_deg = 30;
  classifier.train(as::sim::turntable_views(world, training));
  classifier.save((folder / "classifier.yml").string());
  as::grip::LearnerParameters<double> parameters;
  as::grip::MonteCarloLearner<double> learner(parameters);
  for (const double pose_deg : {10.0, 120.0, 250.0}) {
    learner.add_episode({{1, as::core::deg_to_rad(pose_deg), as::core::deg_to_rad(90.0), 8.0}});
  }
  as::grip::save_learner(learner, (folder / "grip_samples.txt").string());
  return folder;
}

}  // namespace

TEST_CASE("ros launch: sim.launch runs the task, its estimate converges on the sim's ground truth") {
  auto& graph = as::test::RosGraph::instance();
  const fs::path models = write_models(graph.home() / "models");
  ::setenv("ROS_PACKAGE_PATH", fs::path(ACTIVESENSE_ROS_PACKAGE_DIR).parent_path().c_str(), 1);

  ros::NodeHandle node;
  std::map<std::int64_t, Eigen::Vector3d> truth;  // by stamp
  std::deque<std::pair<std::int64_t, Eigen::Vector3d>> estimates;
  std::deque<double> sd;
  std::string phase;
  auto truth_subscriber = node.subscribe<geometry_msgs::PointStamped>(
      "/sim/ground_truth", 100, [&](const geometry_msgs::PointStampedConstPtr& m) {
        truth[std::int64_t(m->header.stamp.toNSec())] = {m->point.x, m->point.y, m->point.z};
      });
  auto estimate_subscriber = node.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/activesense_node/target_with_covariance", 100, [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr& m) {
        const auto& p = m->pose.pose.position;
        estimates.emplace_back(std::int64_t(m->header.stamp.toNSec()), Eigen::Vector3d(p.x, p.y, p.z));
        sd.push_back(std::sqrt(m->pose.covariance[0] + m->pose.covariance[7] + m->pose.covariance[14]));
      });
  auto phase_subscriber =
      node.subscribe<std_msgs::String>("/activesense_node/phase", 10, [&](const std_msgs::StringConstPtr& m) { phase = m->data; });
  std::string report;
  auto report_subscriber = node.subscribe<std_msgs::String>(
      "/activesense_node/report", 1, [&](const std_msgs::StringConstPtr& m) { report = m->data; });
  sensor_msgs::JointState joints;
  auto joint_subscriber = node.subscribe<sensor_msgs::JointState>(
      "/joint_states", 10, [&](const sensor_msgs::JointStateConstPtr& m) { joints = *m; });
  std::string image_frame;
  auto info_subscriber = node.subscribe<sensor_msgs::CameraInfo>(
      "/stereo/left/camera_info", 2, [&](const sensor_msgs::CameraInfoConstPtr& m) { image_frame = m->header.frame_id; });
  visualization_msgs::MarkerArray target_markers;
  auto marker_subscriber = node.subscribe<visualization_msgs::MarkerArray>(
      "/activesense_node/markers", 10, [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        if (!m->markers.empty() && m->markers[0].ns == "target") target_markers = *m;
      });
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  // 10 frames per wall second, not the launch file's 25: the tests beside this one take the
  // cores. (With two busy loops beside it on the 2 cores, the run passed 4 of 4 at 25 and at 10;
  // before the readings were aligned with the frames' stamps it lost the target at both.)
  const fs::path bag_file = graph.home() / "run.bag";
  const fs::path launch_output = graph.home() / "sim_launch_run.txt";
  as::test::ChildProcess launch({"roslaunch", "activesense", "sim.launch", "models:=" + models.string(),
                                 "autostart:=run", "rate_hz:=10", "record_bag:=" + bag_file.string()},
                                launch_output);
  // 75 estimates (3 s of the run) matched with the truth of the same frame.
  std::vector<double> errors;
  const bool converged = as::test::wait_until(
      [&] {
        while (!estimates.empty() && truth.count(estimates.front().first)) {
          // The tracked point is on the object's surface; the task's nominal radius puts it on
          // the axis, where the truth is (as the task does for its distances).
          const Eigen::Vector3d q = estimates.front().second;
          const Eigen::Vector3d horizontal = Eigen::Vector3d(q.x(), q.y(), 0.0).normalized();
          const Eigen::Vector3d axis = q + 0.04 * horizontal;
          errors.push_back((axis - truth.at(estimates.front().first)).norm());
          estimates.pop_front();
        }
        return errors.size() >= 75 || !launch.running() || phase == "failed";
      },
      std::chrono::seconds(240));
  INFO("phase " << phase << " (report: " << report << "), " << errors.size() << " estimates matched, roslaunch "
                 << (launch.running() ? "running" : "ended") << "; the end of its output:\n"
                 << as::test::tail(launch_output, 40));
  REQUIRE(converged);
  REQUIRE(errors.size() >= 75);
  // The first estimate triangulates the operator's selection; after 3 s of tracking while the
  // robot approaches, the error left is the tracked surface point's offset from the nominal
  // radius and the EKF's noise (measured 6.5 mm, docs/ros.md); the filter's uncertainty shrinks.
  std::vector<double> last(errors.end() - 25, errors.end());
  std::sort(last.begin(), last.end());
  const double median = last[12];
  WARN("axis error: first " << errors.front() << " m, median of the last 25 " << median << " m; position sd first "
                             << sd.front() << " m, last " << sd.back() << " m");
  // The simulated head's calibration error (#19) biases the distance: +20 mm at 1 m to +150 mm
  // at 3 m on average (docs/sim.md); measured 88.6 mm here at about 2.5 m (6.5 mm before it).
  CHECK(median < 0.15);
  CHECK(sd.back() < 0.5 * sd.front());  // measured 0.34
  CHECK(phase != "failed");

  // TF from the URDF: the left image's frame in the head frame at a joint state's stamp is
  // StereoHead's camera pose at that state's angles (the nominal head the node knows).
  CHECK(image_frame == "left_camera_optical_frame");
  const sensor_msgs::JointState at = joints;
  REQUIRE(at.name.size() >= 3);
  std::map<std::string, double> angle;
  for (std::size_t i = 0; i < at.name.size(); ++i) angle[at.name[i]] = at.position[i];
  const bool placed = as::test::wait_until(
      [&] {
        return tf_buffer.canTransform("activesense_head", "left_camera_optical_frame", at.header.stamp) &&
               tf_buffer.canTransform("base_link", "right_camera_optical_frame", at.header.stamp);
      },
      std::chrono::seconds(10));
  REQUIRE(placed);
  const auto t = tf_buffer.lookupTransform("activesense_head", "left_camera_optical_frame", at.header.stamp).transform;
  Eigen::Isometry3d tf_pose = Eigen::Isometry3d::Identity();
  tf_pose.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).toRotationMatrix();
  tf_pose.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  const as::geometry::HeadJointState<double> q{angle.at("head_tilt"), angle.at("head_vergence_left"),
                                               angle.at("head_vergence_right")};
  const Eigen::Isometry3d expected = as::geometry::StereoHead<double>(0.30).head_from_camera(as::geometry::Side::left, q);
  CHECK((tf_pose.matrix() - expected.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  // The markers: the tracked point and its ellipsoid in the head frame.
  REQUIRE(target_markers.markers.size() >= 2);
  CHECK(target_markers.markers[0].header.frame_id == "activesense_head");
  CHECK(target_markers.markers[1].type == visualization_msgs::Marker::SPHERE);
  CHECK(target_markers.markers[1].scale.x > 0.0);

  std_srvs::Trigger stop;
  REQUIRE(ros::service::call("/activesense_node/stop", stop));
  CHECK(stop.response.success);
  CHECK(launch.stop(std::chrono::seconds(30)));
  CHECK_FALSE(launch.group_alive(std::chrono::seconds(10)));

  // The node recorded the run (~record_bag) on the robot's topics: it replays.
  as::ros::BagReader bag(bag_file);
  const as::ros::RobotTopics topics;
  const std::size_t frames = bag.topics().at("/stereo/left/image_raw").messages;
  CHECK(frames >= 75);
  CHECK(bag.topics().at("/joint_states").messages == frames);
  CHECK(bag.topics().at("/odom").messages == frames);
  as::ros::BagCamera camera(bag, topics.left_camera);
  REQUIRE(as::hw::bring_up(camera) == as::hw::DeviceStatus::ok);
  as::hw::Frame frame;
  std::size_t replayed = 0;
  while (camera.grab(frame, std::chrono::milliseconds(10)) == as::hw::DeviceStatus::ok) ++replayed;
  CHECK(replayed == frames);
  CHECK(frame.image.cols == 640);
}

TEST_CASE("ros launch: drivers that stop publishing mid-run fail the run naming the camera, the base stopped, "
          "the node up and reporting") {
  // The fault matrix over ROS (docs/reliability.md): the simulated robot's drivers (the sim
  // bridge) stopped with SIGSTOP in the approach, as a hung driver process or a cut network
  // would leave the topics; the bridge is a required node, so killing it would end the launch.
  auto& graph = as::test::RosGraph::instance();
  const fs::path models = write_models(graph.home() / "models_silenced");
  ::setenv("ROS_PACKAGE_PATH", fs::path(ACTIVESENSE_ROS_PACKAGE_DIR).parent_path().c_str(), 1);
  ros::NodeHandle node;
  std::string phase, report;
  auto phase_subscriber =
      node.subscribe<std_msgs::String>("/activesense_node/phase", 10, [&](const std_msgs::StringConstPtr& m) { phase = m->data; });
  auto report_subscriber = node.subscribe<std_msgs::String>(
      "/activesense_node/report", 1, [&](const std_msgs::StringConstPtr& m) { report = m->data; });
  std::optional<geometry_msgs::Twist> last_velocity;
  auto velocity_subscriber = node.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 10, [&](const geometry_msgs::TwistConstPtr& m) { last_velocity = *m; });
  const fs::path launch_output = graph.home() / "sim_launch_silenced.txt";
  as::test::ChildProcess launch({"roslaunch", "activesense", "sim.launch", "models:=" + models.string(),
                                 "autostart:=run", "rate_hz:=10"},
                                launch_output);
  const bool approaching = as::test::wait_until([&] { return phase == "approach" || !launch.running(); },
                                                std::chrono::seconds(180));
  INFO("phase " << phase << " (report: " << report << "); the end of roslaunch's output:\n"
                << as::test::tail(launch_output, 40));
  REQUIRE(approaching);
  REQUIRE(phase == "approach");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  // The bridge's process, as roslaunch announced it ("process[activesense_sim_bridge-2]: started
  // with pid [581]"; roslaunch starts each node in a session of its own).
  const std::string text = as::test::tail(launch_output, 100000);
  std::smatch started;
  REQUIRE(std::regex_search(text, started, std::regex(R"(activesense_sim_bridge-\d+\]: started with pid \[(\d+)\])")));
  const pid_t bridge = pid_t(std::stol(started[1].str()));
  REQUIRE(::kill(bridge, SIGSTOP) == 0);
  // The node publishes its report, then its phase: wait for both (the test once read the phase
  // between the two).
  const bool reported = as::test::wait_until(
      [&] { return (!report.empty() && phase == "failed") || !launch.running(); }, std::chrono::seconds(60));
  ::kill(bridge, SIGCONT);
  INFO("report: " << report);
  REQUIRE(reported);
  CHECK(report.rfind("failed: camera: timeout", 0) == 0);
  CHECK(report.find("last phase approach") != std::string::npos);
  CHECK(phase == "failed");
  REQUIRE(last_velocity);  // the base's last command: stop
  CHECK(last_velocity->linear.x == 0.0);
  CHECK(last_velocity->linear.y == 0.0);
  CHECK(last_velocity->angular.z == 0.0);
  // The node is up: it answers its services, and the launch runs on.
  CHECK(launch.running());
  std_srvs::Trigger stop;
  CHECK(ros::service::call("/activesense_node/stop", stop));
  CHECK(launch.stop(std::chrono::seconds(30)));
}

TEST_CASE("ros launch: a training session waits for ratings that come seconds after each request") {
  auto& graph = as::test::RosGraph::instance();
  const fs::path models = write_models(graph.home() / "training_models");
  fs::remove(models / "grip_samples.txt");  // the session writes the learnt samples there
  ::setenv("ROS_PACKAGE_PATH", fs::path(ACTIVESENSE_ROS_PACKAGE_DIR).parent_path().c_str(), 1);

  ros::NodeHandle node;
  std::string phase, report;
  std::vector<std::string> phases;
  int estimates = 0;
  auto phase_subscriber = node.subscribe<std_msgs::String>("/activesense_node/phase", 100,
                                                           [&](const std_msgs::StringConstPtr& m) {
                                                             if (phases.empty() || phases.back() != m->data) {
                                                               phases.push_back(m->data);
                                                             }
                                                             phase = m->data;
                                                           });
  auto report_subscriber = node.subscribe<std_msgs::String>(
      "/activesense_node/report", 1, [&](const std_msgs::StringConstPtr& m) { report = m->data; });
  auto estimate_subscriber = node.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/activesense_node/target_with_covariance", 100,
      [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr&) { ++estimates; });
  auto rating = node.advertise<std_msgs::Int32>("/activesense_node/rate_trial", 1);

  const fs::path launch_output = graph.home() / "sim_launch_training.txt";
  as::test::ChildProcess launch({"roslaunch", "activesense", "sim.launch", "models:=" + models.string(),
                                 "autostart:=training", "training_trials:=2", "rate_hz:=10"},
                                launch_output);
  // Each time the node asks (the rate phase), a person takes 4 s of wall time (40 frames at
  // 10 Hz) before rating; meanwhile the node keeps stepping and publishing its estimate.
  int rated = 0;
  const bool finished = as::test::wait_until(
      [&] {
        if (phase == "rate" && rated < 2) {
          const int before = estimates;
          const auto asked = std::chrono::steady_clock::now();
          while (std::chrono::steady_clock::now() - asked < std::chrono::seconds(4)) {
            ros::spinOnce();
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
          CHECK(estimates > before + 10);  // the node went on publishing while it waited
          CHECK(phase == "rate");          // and waited, without a timeout
          std_msgs::Int32 message;
          message.data = 4 + 3 * rated++;
          rating.publish(message);
          // Until the node has left the rate phase, no second rating.
          as::test::wait_until([&] { return phase != "rate" || !launch.running(); }, std::chrono::seconds(20));
        }
        return !report.empty() || !launch.running();
      },
      std::chrono::seconds(400));
  INFO("phases: " << [&] {
    std::string all;
    for (const auto& p : phases) all += p + " ";
    return all;
  }() << "; report: " << report << "; the end of roslaunch's output:\n"
          << as::test::tail(launch_output, 40));
  REQUIRE(finished);
  CHECK(rated == 2);
  CHECK(report.rfind("success", 0) == 0);
  CHECK(report.find("2 trials learnt") != std::string::npos);
  CHECK(launch.stop(std::chrono::seconds(30)));
  CHECK_FALSE(launch.group_alive(std::chrono::seconds(10)));
  // The learnt samples are the two ratings given.
  const auto learnt = as::grip::load_learner<double>((models / "grip_samples.txt").string());
  REQUIRE(learnt.episodes().size() == 2);
  CHECK(learnt.episodes()[0].front().rating == 4.0);
  CHECK(learnt.episodes()[1].front().rating == 7.0);
}
