// The topic devices on a real ROS master (started by the test on a free loopback port): what
// they publish is what a robot's controllers expect, what they read is what a robot's drivers
// publish, at the stamps asked (the reading contract), and silence, bad values and bad messages
// give statuses, not crashes.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Float64.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/ros/conversions.hpp"
#include "activesense/ros/robot_topics.hpp"
#include "activesense/ros/topic_robot.hpp"
#include "activesense/task/base_controllers.hpp"
#include "support/device_contract.hpp"
#include "support/ros_graph.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using as::test::wait_until;
using Catch::Matchers::Contains;
using namespace std::chrono_literals;

namespace {

const auto latest = as::hw::ReadingTime::latest();

// A name of this test's own, so that tests in one process do not hear each other.
std::string unique(const std::string& name) {
  static int counter = 0;
  return "/test" + std::to_string(++counter) + "/" + name;
}

template <typename Message>
struct Inbox {
  std::vector<Message> messages;
  ros::Subscriber subscriber;
  Inbox(ros::NodeHandle& node, const std::string& topic)
      : subscriber(node.subscribe<Message>(topic, 100, [this](const boost::shared_ptr<const Message>& m) {
          messages.push_back(*m);
        })) {}
};

sensor_msgs::JointState joint_state(const std::vector<std::string>& names, const std::vector<double>& positions,
                                    const std::vector<double>& velocities = {}, const std::vector<double>& efforts = {},
                                    std::int64_t stamp_ns = 1000) {
  sensor_msgs::JointState message;
  message.header.stamp = as::ros::to_ros_time(as::core::Stamp(stamp_ns));
  message.name = names;
  message.position = positions;
  message.velocity = velocities;
  message.effort = efforts;
  return message;
}

// Publishes until the device has heard one message (late-joining subscribers miss the first).
template <typename Message, typename Heard>
bool publish_until(ros::Publisher& publisher, const Message& message, Heard heard) {
  for (int i = 0; i < 100; ++i) {
    publisher.publish(message);
    if (heard()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

}  // namespace

TEST_CASE("ros devices: a camera delivers published images with their stamps and its camera_info") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const as::ros::CameraTopics topics{unique("image_raw"), unique("camera_info"), as::ros::ImageTransport::raw};
  as::ros::TopicCamera camera(node, topics);
  as::hw::Frame frame;
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::not_active);
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  CHECK(camera.grab(frame, 50ms) == DeviceStatus::timeout);  // nothing published yet

  auto images = node.advertise<sensor_msgs::Image>(topics.image, 10);
  auto infos = node.advertise<sensor_msgs::CameraInfo>(topics.camera_info, 10);
  REQUIRE(wait_until([&] { return images.getNumSubscribers() == 1 && infos.getNumSubscribers() == 1; }));
  cv::Mat grey(60, 80, CV_8UC1);
  cv::randu(grey, 0, 256);
  const as::geometry::PinholeIntrinsics<double> k{812.5, 810.25, 40.5, 29.5, 80, 60};
  infos.publish(as::ros::to_camera_info(k, as::core::Stamp(5), "cam"));
  images.publish(as::ros::to_image_message(grey, as::core::Stamp(1234567890123), "cam"));
  REQUIRE(camera.grab(frame, 2s) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 1234567890123);
  CHECK(cv::norm(frame.image, grey, cv::NORM_INF) == 0.0);
  REQUIRE(wait_until([&] {
    camera.grab(frame, 10ms);
    return camera.calibration().has_value();
  }));
  CHECK(camera.calibration()->intrinsics.fx == 812.5);
  CHECK(camera.calibration()->intrinsics.cy == 29.5);

  // A 16-bit image is an invalid reading with the reason; the camera carries on.
  auto deep = as::ros::to_image_message(grey, as::core::Stamp(2), "cam");
  deep.encoding = sensor_msgs::image_encodings::MONO16;
  deep.step *= 2;
  deep.data.resize(deep.data.size() * 2);
  images.publish(deep);
  CHECK(camera.grab(frame, 2s) == DeviceStatus::invalid_reading);
  CHECK_THAT(camera.last_error(), Contains("mono16"));
  images.publish(as::ros::to_image_message(grey, as::core::Stamp(3), "cam"));
  REQUIRE(camera.grab(frame, 2s) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 3);
  // An uncalibrated camera_info (K all zero) is counted and ignored; frames still come.
  const std::size_t errors = camera.errors();
  infos.publish(sensor_msgs::CameraInfo());
  images.publish(as::ros::to_image_message(grey, as::core::Stamp(4), "cam"));
  REQUIRE(camera.grab(frame, 2s) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 4);
  REQUIRE(wait_until([&] { camera.grab(frame, 10ms); return camera.errors() == errors + 1; }));
  CHECK(camera.calibration()->intrinsics.fx == 812.5);
  // Deactivated, the camera unsubscribes.
  REQUIRE(camera.deactivate() == DeviceStatus::ok);
  CHECK(wait_until([&] { return images.getNumSubscribers() == 0; }));
}

TEST_CASE("ros devices: a camera on a CompressedImage topic decodes PNG losslessly") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const as::ros::CameraTopics topics{unique("image_raw/compressed"), unique("camera_info"),
                                     as::ros::ImageTransport::compressed};
  as::ros::TopicCamera camera(node, topics);
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  auto images = node.advertise<sensor_msgs::CompressedImage>(topics.image, 10);
  REQUIRE(wait_until([&] { return images.getNumSubscribers() == 1; }));
  cv::Mat bgr(30, 40, CV_8UC3);
  cv::randu(bgr, 0, 256);
  sensor_msgs::CompressedImage message;
  message.header.stamp = ros::Time(17, 5);
  message.format = "bgr8; png compressed ";
  cv::imencode(".png", bgr, message.data);
  images.publish(message);
  as::hw::Frame frame;
  REQUIRE(camera.grab(frame, 2s) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 17000000005);
  CHECK(cv::norm(frame.image, bgr, cv::NORM_INF) == 0.0);
}

TEST_CASE("ros devices: a stereo pair is matched by stamp within the slop, unmatched frames dropped") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const as::ros::CameraTopics left{unique("left/image_raw"), unique("left/camera_info"), as::ros::ImageTransport::raw};
  const as::ros::CameraTopics right{unique("right/image_raw"), unique("right/camera_info"),
                                    as::ros::ImageTransport::raw};
  as::ros::StereoTopicCameras pair(node, left, right, 3ms, 10);
  REQUIRE(as::hw::bring_up(pair.left()) == DeviceStatus::ok);
  REQUIRE(as::hw::bring_up(pair.right()) == DeviceStatus::ok);
  auto l = node.advertise<sensor_msgs::Image>(left.image, 20);
  auto r = node.advertise<sensor_msgs::Image>(right.image, 20);
  REQUIRE(wait_until([&] { return l.getNumSubscribers() == 1 && r.getNumSubscribers() == 1; }));
  const cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(1));
  // 40 ms frames; the right camera lags 1 ms; frame 2's right image is lost; frame 4's arrives
  // 20 ms late, beyond the slop.
  const std::int64_t t0 = 1000000000, period = 40000000;
  for (int i = 0; i < 7; ++i) {
    const std::int64_t t = t0 + i * period;
    l.publish(as::ros::to_image_message(grey, as::core::Stamp(t), "l"));
    if (i == 2) continue;
    r.publish(as::ros::to_image_message(grey, as::core::Stamp(t + (i == 4 ? 20000000 : 1000000)), "r"));
    std::this_thread::sleep_for(5ms);
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  as::hw::Frame a, b;
  while (pair.left().grab(a, 1s) == DeviceStatus::ok) {
    REQUIRE(pair.right().grab(b, 10ms) == DeviceStatus::ok);
    pairs.emplace_back(a.stamp.ns() - t0, b.stamp.ns() - t0);
    CHECK(a.sequence == b.sequence);
  }
  // Every pair agrees within the slop; frames 2 and 4 have no partner. (The approximate-time
  // policy emits a pair once a later message shows it is the best match: the last frame waits.)
  for (const auto& [tl, tr] : pairs) CHECK(std::abs(tl - tr) <= 3000000);
  std::vector<std::int64_t> left_stamps;
  for (const auto& p : pairs) left_stamps.push_back(p.first / period);
  CHECK(std::find(left_stamps.begin(), left_stamps.end(), 2) == left_stamps.end());
  CHECK(std::find(left_stamps.begin(), left_stamps.end(), 4) == left_stamps.end());
  CHECK(pairs.size() >= 4);
  // The pair unsubscribes once both cameras are deactivated, not before.
  REQUIRE(pair.left().deactivate() == DeviceStatus::ok);
  wait_until([] { return false; }, 200ms);
  CHECK(l.getNumSubscribers() == 1);
  REQUIRE(pair.right().deactivate() == DeviceStatus::ok);
  CHECK(wait_until([&] { return l.getNumSubscribers() == 0 && r.getNumSubscribers() == 0; }));
  CHECK_THROWS_AS(as::ros::StereoTopicCameras(node, left, {right.image, right.camera_info,
                                                           as::ros::ImageTransport::compressed}),
                  as::core::InvalidArgument);
}

TEST_CASE("ros devices: the head sends JointTrajectory goals timed by the speeds and reads JointState") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const std::string states = unique("joint_states"), command = unique("head_controller/command");
  as::ros::JointStateListener listener(node, states);
  as::ros::JointCommander commander(node, {as::ros::JointCommandMode::trajectory, command, {}});
  as::ros::TopicHead head(as::geometry::StereoHead<double>(0.3), listener, commander);
  Inbox<trajectory_msgs::JointTrajectory> sent(node, command);
  auto publisher = node.advertise<sensor_msgs::JointState>(states, 10);
  REQUIRE(as::hw::bring_up(head) == DeviceStatus::ok);
  as::hw::HeadState state;
  CHECK(head.read_state(state, latest, 50ms) == DeviceStatus::timeout);  // never heard

  const auto names = as::ros::HeadJointNames().all();
  REQUIRE(publish_until(publisher, joint_state(names, {0.1, 0.2, -0.2}, {0.0, 0.0, 0.0}, {}, 77),
                        [&] { return head.read_state(state, latest, 20ms) == DeviceStatus::ok; }));
  CHECK(state.joints.tilt_rad == 0.1);
  CHECK(state.joints.vergence_left_rad == 0.2);
  CHECK(state.joints.vergence_right_rad == -0.2);
  CHECK(state.stamp.ns() == 77);
  CHECK_FALSE(state.moving);

  REQUIRE(wait_until([&] { return commander.subscribers() == 1; }));
  REQUIRE(head.command({0.3, 0.1, -0.1}, {0.5, 0.2}, 1s) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return sent.messages.size() == 1; }));
  const auto& goal = sent.messages.front();
  CHECK(goal.joint_names == names);
  REQUIRE(goal.points.size() == 1);
  CHECK(goal.points[0].positions == std::vector<double>{0.3, 0.1, -0.1});
  // The longest motion: a vergence, 0.1 rad at 0.2 rad/s (the tilt takes 0.2 rad at 0.5 rad/s: 0.4 s).
  CHECK(goal.points[0].time_from_start.toSec() == Approx(0.5).epsilon(1e-9));
  // Outside the limits or non-finite: nothing is sent.
  CHECK(head.command({as::core::deg_to_rad(80.0), 0.0, 0.0}, {}, 1s) == DeviceStatus::invalid_argument);
  CHECK(head.command({std::nan(""), 0.0, 0.0}, {}, 1s) == DeviceStatus::invalid_argument);
  CHECK(head.command({0.0, 0.0, 0.0}, {-1.0, 0.0}, 1s) == DeviceStatus::invalid_argument);
  std::this_thread::sleep_for(100ms);
  wait_until([] { return false; }, 100ms);
  CHECK(sent.messages.size() == 1);
  // A joint still moving, and a malformed message (names and positions disagree) ignored.
  publisher.publish(joint_state(names, {0.2, 0.1, -0.1}, {0.4, 0.0, 0.0}, {}, 78));
  REQUIRE(wait_until([&] { return head.read_state(state, latest, 10ms) == DeviceStatus::ok && state.stamp.ns() == 78; }));
  CHECK(state.moving);
  publisher.publish(joint_state(names, {0.2, 0.1}, {}, {}, 79));
  REQUIRE(wait_until([&] { listener.poll(); return listener.malformed() == 1; }));
  REQUIRE(head.read_state(state, latest, 10ms) == DeviceStatus::ok);
  CHECK(state.stamp.ns() == 78);
  // A non-finite reading.
  publisher.publish(joint_state(names, {std::nan(""), 0.1, -0.1}, {}, {}, 80));
  REQUIRE(wait_until([&] { return head.read_state(state, latest, 10ms) == DeviceStatus::invalid_reading; }));
}

TEST_CASE("ros devices: joint readings at a stamp are interpolated from the samples kept, too old, or not yet") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const std::string states = unique("joint_states");
  as::ros::JointStateListener listener(node, states, 3);
  auto publisher = node.advertise<sensor_msgs::JointState>(states, 10);
  REQUIRE(wait_until([&] { return publisher.getNumSubscribers() == 1; }));
  for (const std::int64_t stamp : {100, 300, 200, 400}) {  // 300 and 200 out of order
    publisher.publish(joint_state({"a"}, {double(stamp)}, {}, {}, stamp));
  }
  std::vector<as::ros::JointSample> samples;
  const auto at = [](std::int64_t stamp_ns) { return as::hw::ReadingTime::at(as::core::Stamp(stamp_ns)); };
  REQUIRE(wait_until([&] { listener.poll(); return listener.messages() == 4; }));
  REQUIRE(listener.read({"a"}, samples, latest, 10ms) == DeviceStatus::ok);
  CHECK(samples[0].position == 400.0);
  REQUIRE(listener.read({"a"}, samples, at(250), 10ms) == DeviceStatus::ok);
  CHECK(samples[0].position == 250.0);  // halfway from 200 to 300
  CHECK(samples[0].stamp.ns() == 250);
  REQUIRE(listener.read({"a"}, samples, at(300), 10ms) == DeviceStatus::ok);
  CHECK(samples[0].position == 300.0);
  CHECK(listener.read({"a"}, samples, at(150), 10ms) == DeviceStatus::too_old);  // 100 is no longer kept
  // A stamp the joints have not reached: not_yet after the timeout, or the sample once it comes.
  const auto start = std::chrono::steady_clock::now();
  CHECK(listener.read({"a"}, samples, at(500), 100ms) == DeviceStatus::not_yet);
  CHECK(std::chrono::steady_clock::now() - start >= 100ms);
  publisher.publish(joint_state({"a"}, {500.0}, {}, {}, 500));
  REQUIRE(listener.read({"a"}, samples, at(500), 2s) == DeviceStatus::ok);
  CHECK(samples[0].position == 500.0);
  CHECK(listener.read({"b"}, samples, latest, 10ms) == DeviceStatus::timeout);
  CHECK(listener.read({"b"}, samples, at(500), 10ms) == DeviceStatus::not_yet);
}

TEST_CASE("ros devices: Float64 commands go to one topic per joint, a joint without one is refused") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const std::string states = unique("joint_states");
  const as::ros::HeadJointNames names;
  std::map<std::string, std::string> topics;
  for (const auto& joint : names.all()) topics[joint] = unique(joint + "_position_controller/command");
  as::ros::JointStateListener listener(node, states);
  as::ros::JointCommander commander(node, {as::ros::JointCommandMode::float64, "", topics});
  as::ros::TopicHead head(as::geometry::StereoHead<double>(0.3), listener, commander);
  Inbox<std_msgs::Float64> tilt(node, topics.at(names.tilt)), right(node, topics.at(names.vergence_right));
  REQUIRE(as::hw::bring_up(head) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return tilt.subscriber.getNumPublishers() == 1 && right.subscriber.getNumPublishers() == 1; }));
  REQUIRE(head.command({0.25, 0.05, -0.125}, {}, 50ms) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return tilt.messages.size() == 1 && right.messages.size() == 1; }));
  CHECK(tilt.messages[0].data == 0.25);
  CHECK(right.messages[0].data == -0.125);

  topics.erase(names.vergence_left);
  as::ros::JointCommander partial(node, {as::ros::JointCommandMode::float64, "", topics});
  CHECK_THROWS_WITH(as::ros::TopicHead(as::geometry::StereoHead<double>(0.3), listener, partial),
                    Contains("head_vergence_left"));
}

TEST_CASE("ros devices: a lens reads its zoom joint through its calibration and refuses what it cannot do") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const std::string states = unique("joint_states"), command = unique("zoom_controller/command");
  as::ros::JointStateListener listener(node, states);
  as::ros::JointCommander commander(node, {as::ros::JointCommandMode::trajectory, command, {}});
  const auto calibration = as::geometry::ZoomLensModel<double>::parametric({}, 10.0, 1000.0);
  as::ros::TopicLens lens(calibration, listener, commander, "zoom_left");
  Inbox<trajectory_msgs::JointTrajectory> sent(node, command);
  auto publisher = node.advertise<sensor_msgs::JointState>(states, 10);
  REQUIRE(as::hw::bring_up(lens) == DeviceStatus::ok);
  as::hw::LensState state;
  REQUIRE(publish_until(publisher, joint_state({"zoom_left", "zoom_right"}, {250.0, 900.0}),
                        [&] { return lens.read_state(state, latest, 20ms) == DeviceStatus::ok; }));
  CHECK(state.position == 250.0);
  CHECK(state.intrinsics.fx == calibration.intrinsics(250.0).fx);
  CHECK_FALSE(state.moving);  // no goal yet, no velocity published

  REQUIRE(wait_until([&] { return commander.subscribers() == 1; }));
  REQUIRE(lens.command_focal_length(1000.0, 50ms) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return sent.messages.size() == 1; }));
  CHECK(sent.messages[0].joint_names == std::vector<std::string>{"zoom_left"});
  CHECK(sent.messages[0].points[0].positions[0] == Approx(calibration.focal_to_position(1000.0)));
  REQUIRE(lens.read_state(state, latest, 20ms) == DeviceStatus::ok);
  CHECK(state.moving);  // far from the goal, and no velocity says otherwise
  CHECK(lens.command_position(1200.0, 50ms) == DeviceStatus::invalid_argument);
  CHECK(lens.command_focal_length(100.0, 50ms) == DeviceStatus::invalid_argument);
  // A position the calibration does not cover (another unit?) is not silently clamped.
  publisher.publish(joint_state({"zoom_left"}, {4000.0}, {}, {}, 2000));
  REQUIRE(wait_until([&] { return lens.read_state(state, latest, 10ms) == DeviceStatus::invalid_reading; }));
}

TEST_CASE("ros devices: the gripper commands its jaw and lift and reads holding from the jaw's effort") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  const std::string states = unique("joint_states"), command = unique("gripper_controller/command");
  as::ros::JointStateListener listener(node, states);
  as::ros::JointCommander commander(node, {as::ros::JointCommandMode::trajectory, command, {}});
  const as::ros::GripperJoints c;
  as::ros::TopicGripper gripper(listener, commander, c);
  Inbox<trajectory_msgs::JointTrajectory> sent(node, command);
  auto publisher = node.advertise<sensor_msgs::JointState>(states, 10);
  REQUIRE(as::hw::bring_up(gripper) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return commander.subscribers() == 1; }));
  as::hw::GripperState state;
  std::int64_t stamp = 1000;  // after the first message's
  const auto reads = [&](double jaw, double jaw_velocity, double effort, double lift) {
    ++stamp;
    publisher.publish(joint_state({c.jaw, c.lift}, {jaw, lift}, {jaw_velocity, 0.0}, {effort, 0.0}, stamp));
    REQUIRE(wait_until([&] { return gripper.read_state(state, latest, 10ms) == DeviceStatus::ok && state.stamp.ns() == stamp; }));
  };
  REQUIRE(publish_until(publisher, joint_state({c.jaw, c.lift}, {c.jaw_open, c.lift_down}, {0.0, 0.0}, {0.0, 0.0}),
                        [&] { return gripper.read_state(state, latest, 20ms) == DeviceStatus::ok; }));
  CHECK_FALSE(state.closed);
  CHECK_FALSE(state.holding);
  CHECK(std::isnan(state.grip_position_m));

  REQUIRE(gripper.close(50ms) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return sent.messages.size() == 1; }));
  CHECK(sent.messages[0].joint_names == std::vector<std::string>{c.jaw});
  CHECK(sent.messages[0].points[0].positions[0] == c.jaw_closed);
  reads(0.07, -0.1, 0.3, c.lift_down);  // closing
  CHECK(state.busy);
  CHECK_FALSE(state.closed);
  reads(0.06, 0.0, 2.0 * c.holding_effort, c.lift_down);  // stalled on the object, pressing
  CHECK_FALSE(state.busy);
  CHECK(state.closed);
  CHECK(state.holding);
  reads(c.jaw_closed, 0.0, 0.0, c.lift_down);  // closed on nothing
  CHECK(state.closed);
  CHECK_FALSE(state.holding);

  REQUIRE(gripper.lift(50ms) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return sent.messages.size() == 2; }));
  CHECK(sent.messages[1].joint_names == std::vector<std::string>{c.lift});
  CHECK(sent.messages[1].points[0].positions[0] == c.lift_up);
  reads(0.06, 0.0, 2.0, c.lift_up);
  CHECK(state.lifted);
  CHECK(state.holding);
}

TEST_CASE("ros devices: the base sends cmd_vel, reads odom, and drives a relative motion from odometry") {
  as::test::RosGraph::instance();
  ros::NodeHandle node;
  as::ros::BaseTopics topics;
  topics.cmd_vel = unique("cmd_vel");
  topics.odometry = unique("odom");
  as::ros::TopicBase base(node, topics);
  Inbox<geometry_msgs::Twist> sent(node, topics.cmd_vel);
  auto odom = node.advertise<nav_msgs::Odometry>(topics.odometry, 10);
  REQUIRE(as::hw::bring_up(base) == DeviceStatus::ok);
  as::hw::Odometry odometry;
  CHECK(base.read_odometry(odometry, latest, 50ms) == DeviceStatus::timeout);
  REQUIRE(wait_until([&] { return sent.subscriber.getNumPublishers() == 1; }));
  REQUIRE(base.command_velocity({0.1, -0.05, 0.2}, 50ms) == DeviceStatus::ok);
  REQUIRE(wait_until([&] { return sent.messages.size() == 1; }));
  CHECK(sent.messages[0].linear.x == 0.1);
  CHECK(sent.messages[0].linear.y == -0.05);
  CHECK(sent.messages[0].angular.z == 0.2);
  CHECK(base.command_velocity({std::nan(""), 0.0, 0.0}, 50ms) == DeviceStatus::invalid_argument);

  // A simulated base in the test: integrates the last cmd_vel and publishes odometry at 50 Hz.
  as::hw::Pose2 pose{1.0, 2.0, as::core::deg_to_rad(90.0)};
  std::int64_t stamp = 1000000;
  const auto publish_pose = [&] {
    nav_msgs::Odometry message;
    message.header.stamp = as::ros::to_ros_time(as::core::Stamp(stamp));
    message.pose.pose.position.x = pose.x_m;
    message.pose.pose.position.y = pose.y_m;
    message.pose.pose.orientation = as::ros::yaw_to_quaternion(pose.yaw_rad);
    odom.publish(message);
  };
  REQUIRE(publish_until(odom, nav_msgs::Odometry(), [&] { return base.read_odometry(odometry, latest, 10ms) == DeviceStatus::ok; }));
  publish_pose();
  REQUIRE(wait_until([&] { return base.read_odometry(odometry, latest, 10ms) == DeviceStatus::ok && odometry.stamp.ns() == stamp; }));
  CHECK(odometry.pose.yaw_rad == Approx(as::core::deg_to_rad(90.0)));
  // Back off 0.3 m by velocity commands closed on the odometry (as the task does): in the odom
  // frame, along -y (the base faces +y).
  const as::task::RelativeMove move({}, odometry.pose, {-0.3, 0.0, 0.0});
  bool moving = true;
  for (int i = 0; i < 500 && moving; ++i) {
    const auto command = move.step(odometry.pose);
    moving = !command.done;
    REQUIRE(base.command_velocity(command.velocity, 50ms) == DeviceStatus::ok);
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.02));
    if (!sent.messages.empty()) {
      const auto& v = sent.messages.back();
      const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
      pose.x_m += 0.02 * (c * v.linear.x - s * v.linear.y);
      pose.y_m += 0.02 * (s * v.linear.x + c * v.linear.y);
      pose.yaw_rad += 0.02 * v.angular.z;
    }
    stamp += 20000000;
    publish_pose();
    REQUIRE(wait_until([&] { return base.read_odometry(odometry, latest, 10ms) == DeviceStatus::ok && odometry.stamp.ns() == stamp; }));
  }
  CHECK_FALSE(moving);
  CHECK(pose.x_m == Approx(1.0).margin(0.011));
  CHECK(pose.y_m == Approx(1.7).margin(0.011));
  REQUIRE(wait_until([&] { return sent.messages.back().linear.x == 0.0 && sent.messages.back().linear.y == 0.0; }));
  CHECK(base.stop() == DeviceStatus::ok);

  // At a stamp (a frame's), the odometry interpolated between the messages around it.
  const std::int64_t reached = stamp;
  const double reached_x = pose.x_m;
  pose.x_m = 5.0;
  stamp += 20000000;
  publish_pose();
  REQUIRE(wait_until([&] { return base.read_odometry(odometry, latest, 10ms) == DeviceStatus::ok && odometry.stamp.ns() == stamp; }));
  const auto halfway = as::hw::ReadingTime::at(as::core::Stamp(reached + 10000000));
  REQUIRE(base.read_odometry(odometry, halfway, 10ms) == DeviceStatus::ok);
  CHECK(odometry.stamp.ns() == reached + 10000000);
  CHECK(odometry.pose.x_m == Approx(0.5 * (reached_x + 5.0)));
}

namespace {

// The stamps the contract fixtures publish readings at: 1.00, 1.04, ... s.
as::core::Stamp sample_stamp(int k) { return as::core::Stamp(1'000'000'000 + std::int64_t(k) * 40'000'000); }

// What a topic device answers of readings published at sample_stamp(0..4): the newest for
// latest(), halfway between the first two interpolated for a stamp halfway between them, too_old
// before the first, not_yet (after the timeout) for a stamp no message reaches.
template <typename Device>
void expect_topic_readings(as::test::ContractFixture<Device>& fixture, double first_key, double second_key,
                           double last_key) {
  fixture.latest = sample_stamp(4);
  fixture.latest_key = last_key;
  fixture.held = sample_stamp(0) + 20ms;
  fixture.held_key = 0.5 * (first_key + second_key);
  fixture.near = as::core::Duration(0);
  fixture.too_old = sample_stamp(0) - 100ms;
  fixture.ahead = sample_stamp(0) + 10s;
  fixture.waits = true;
}

// A device on a listener and a commander of topics of their own (`make(listener, commander)`
// builds it), configured, the joint states published at sample_stamp(k) with positions(k) of
// `names` and heard, their key_of() `first`, `second`, ..., `last`; a non-finite one at
// sample_stamp(5).
template <typename Interface, typename Device>
class JointTopicFixture final : public as::test::ContractFixture<Interface> {
 public:
  template <typename Make, typename Positions>
  JointTopicFixture(Make make, const std::vector<std::string>& names, Positions positions, double first,
                    double second, double last)
      : names_(names), device_(make(listener_, commander_)) {
    REQUIRE(wait_until([&] { return publisher_.getNumSubscribers() == 1; }));
    for (int k = 0; k < 5; ++k) publisher_.publish(joint_state(names, positions(k), {}, {}, sample_stamp(k).ns()));
    REQUIRE(wait_until([&] {
      listener_.poll();
      return listener_.messages() == 5;
    }));
    REQUIRE(device_.configure() == DeviceStatus::ok);
    expect_topic_readings<Interface>(*this, first, second, last);
  }
  Interface& device() override { return device_; }
  std::optional<as::core::Stamp> non_finite() override {
    publisher_.publish(joint_state(names_, std::vector<double>(names_.size(), std::nan("")), {}, {},
                                   sample_stamp(5).ns()));
    return sample_stamp(5);
  }

 private:
  ros::NodeHandle node_;
  std::string states_ = unique("joint_states");
  as::ros::JointStateListener listener_{node_, states_};
  as::ros::JointCommander commander_{node_, {as::ros::JointCommandMode::trajectory, unique("command"), {}}};
  ros::Publisher publisher_ = node_.advertise<sensor_msgs::JointState>(states_, 10);
  std::vector<std::string> names_;
  Device device_;
};

// Odometry at sample_stamp(k) with x = 0.1 k, heard by a subscriber of the test's (so the base's
// queue has it too). A non-finite one is dropped as it arrives: a read at its stamp is not_yet.
class TopicBaseFixture final : public as::test::ContractFixture<as::hw::Base> {
 public:
  TopicBaseFixture() {
    REQUIRE(wait_until([&] { return odom_.getNumSubscribers() >= 1; }));
    for (int k = 0; k < 5; ++k) publish(k, 0.1 * k);
    REQUIRE(wait_until([&] { return heard_.messages.size() == 5; }));
    REQUIRE(base_.configure() == DeviceStatus::ok);
    expect_topic_readings<as::hw::Base>(*this, 0.0, 0.1, 0.4);
    non_finite_status = DeviceStatus::not_yet;
  }
  as::hw::Base& device() override { return base_; }
  std::optional<as::core::Stamp> non_finite() override {
    publish(5, std::nan(""));
    REQUIRE(wait_until([&] { return heard_.messages.size() == 6; }));
    return sample_stamp(5);
  }

 private:
  void publish(int k, double x) {
    nav_msgs::Odometry message;
    message.header.stamp = as::ros::to_ros_time(sample_stamp(k));
    message.pose.pose.position.x = x;
    message.pose.pose.orientation.w = 1.0;
    odom_.publish(message);
  }
  static as::ros::BaseTopics topics() {
    as::ros::BaseTopics t;
    t.cmd_vel = unique("cmd_vel");
    t.odometry = unique("odom");
    return t;
  }
  ros::NodeHandle node_;
  as::ros::BaseTopics topics_ = topics();
  as::ros::TopicBase base_{node_, topics_};
  Inbox<nav_msgs::Odometry> heard_{node_, topics_.odometry};
  ros::Publisher odom_ = node_.advertise<nav_msgs::Odometry>(topics_.odometry, 10);
};

}  // namespace

TEST_CASE("ros devices: the topic devices keep the reading contract, interpolating at the stamp asked") {
  as::test::RosGraph::instance();
  using Listener = as::ros::JointStateListener;
  using Commander = as::ros::JointCommander;
  SECTION("head") {
    JointTopicFixture<as::hw::Head, as::ros::TopicHead> fixture(
        [](Listener& l, Commander& c) { return as::ros::TopicHead(as::geometry::StereoHead<double>(0.3), l, c); },
        as::ros::HeadJointNames().all(), [](int k) { return std::vector<double>{0.1 * k, -0.05, 0.05}; }, 0.0, 0.1,
        0.4);
    as::test::check_reading_contract(fixture);
  }
  SECTION("lens") {
    const auto calibration = as::geometry::ZoomLensModel<double>::parametric({}, 10.0, 1000.0);
    JointTopicFixture<as::hw::Lens, as::ros::TopicLens> fixture(
        [&](Listener& l, Commander& c) { return as::ros::TopicLens(calibration, l, c, "zoom"); },
        std::vector<std::string>{"zoom"}, [](int k) { return std::vector<double>{200.0 + 100.0 * k}; }, 200.0, 300.0,
        600.0);
    as::test::check_reading_contract(fixture);
  }
  SECTION("gripper") {
    const as::ros::GripperJoints j;
    JointTopicFixture<as::hw::Gripper, as::ros::TopicGripper> fixture(
        [&](Listener& l, Commander& c) { return as::ros::TopicGripper(l, c, j); }, std::vector<std::string>{j.jaw, j.lift},
        [&](int k) { return std::vector<double>{j.jaw_open, k < 2 ? j.lift_down : j.lift_up}; }, 0.0, 0.0,
        1.0);  // lifted from the third on
    as::test::check_reading_contract(fixture);
  }
  SECTION("base") {
    TopicBaseFixture fixture;
    as::test::check_reading_contract(fixture);
  }
}

TEST_CASE("ros devices: a robot whose drivers are silent does not deliver, naming the device, until they publish") {
  as::test::RosGraph::instance();
  ros::NodeHandle node(unique("robot"));
  const auto lens = as::geometry::ZoomLensModel<double>::parametric({}, 10.0);
  as::ros::TopicRobot robot(node, as::ros::TopicRobotConfiguration(lens, lens));
  std::string failure;
  auto start = std::chrono::steady_clock::now();
  CHECK(robot.wait_until_delivering(300ms, failure) == DeviceStatus::timeout);
  CHECK(failure == "camera");
  CHECK(std::chrono::steady_clock::now() - start >= 300ms);
  CHECK(std::chrono::steady_clock::now() - start < 3s);

  // The drivers come up: images and joint states every 20 ms (odometry only once asked).
  const as::ros::RobotTopics topics;
  auto left = node.advertise<sensor_msgs::Image>(topics.left_camera.image, 5);
  auto right = node.advertise<sensor_msgs::Image>(topics.right_camera.image, 5);
  auto joints = node.advertise<sensor_msgs::JointState>(topics.joint_states, 5);
  auto odom = node.advertise<nav_msgs::Odometry>(topics.base.odometry, 5);
  std::atomic<bool> with_odometry{false}, running{true};
  std::thread drivers([&] {
    const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(90));
    for (std::int64_t t = 1000000000; running; t += 20000000) {
      const as::core::Stamp stamp(t);
      joints.publish(joint_state({"head_tilt", "head_vergence_left", "head_vergence_right", "zoom_left", "zoom_right"},
                                 {0.0, 0.0, 0.0, 100.0, 100.0}, {}, {}, t));
      if (with_odometry) odom.publish(as::ros::to_odometry_message(as::hw::Odometry{{}, {}, false, stamp}, stamp, "odom", "base_link"));
      left.publish(as::ros::to_image_message(grey, stamp, "l"));
      right.publish(as::ros::to_image_message(grey, stamp, "r"));
      std::this_thread::sleep_for(20ms);
    }
  });
  CHECK(robot.wait_until_delivering(1500ms, failure) != DeviceStatus::ok);
  CHECK(failure == "base_odometry");
  with_odometry = true;
  start = std::chrono::steady_clock::now();
  CHECK(robot.wait_until_delivering(10s, failure) == DeviceStatus::ok);
  CHECK(failure.empty());
  CHECK(std::chrono::steady_clock::now() - start < 5s);
  running = false;
  drivers.join();
}

TEST_CASE("ros devices: drivers that repeat stamps, jump back in time or publish NaN joints give the rig's statuses") {
  // The fault matrix's rows over topics (docs/reliability.md): what the simulated robot's rig
  // gives the task for these faults, the topic robot's rig gives it too.
  as::test::RosGraph::instance();
  ros::NodeHandle node(unique("faults"));
  const auto lens = as::geometry::ZoomLensModel<double>::parametric({}, 10.0);
  as::ros::TopicRobot robot(node, as::ros::TopicRobotConfiguration(lens, lens));
  const as::ros::RobotTopics topics;
  auto left = node.advertise<sensor_msgs::Image>(topics.left_camera.image, 5);
  auto right = node.advertise<sensor_msgs::Image>(topics.right_camera.image, 5);
  auto joints = node.advertise<sensor_msgs::JointState>(topics.joint_states, 5);
  auto odom = node.advertise<nav_msgs::Odometry>(topics.base.odometry, 5);
  // plain; every pair published twice, 10 ms apart (a driver re-queuing its buffer); every stamp
  // an hour early (the drivers' host's clock jumped back); the left vergence NaN.
  enum class Driver { plain, repeat, clock_back, nan_joint };
  std::atomic<Driver> driver{Driver::plain};
  std::atomic<bool> running{true};
  std::thread drivers([&] {
    const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(90));
    for (std::int64_t t = 10'000'000'000'000; running; t += 20'000'000) {
      const Driver d = driver;
      const as::core::Stamp stamp(d == Driver::clock_back ? t - 3'600'000'000'000 : t);
      const double vergence = d == Driver::nan_joint ? std::nan("") : 0.0;
      joints.publish(joint_state({"head_tilt", "head_vergence_left", "head_vergence_right", "zoom_left", "zoom_right"},
                                 {0.0, vergence, 0.0, 100.0, 100.0}, {}, {}, stamp.ns()));
      odom.publish(as::ros::to_odometry_message(as::hw::Odometry{{}, {}, false, stamp}, stamp, "odom", "base_link"));
      for (int copy = 0; copy < (d == Driver::repeat ? 2 : 1); ++copy) {
        left.publish(as::ros::to_image_message(grey, stamp, "l"));
        right.publish(as::ros::to_image_message(grey, stamp, "r"));
        std::this_thread::sleep_for(d == Driver::repeat ? 10ms : 20ms);
      }
    }
  });
  struct Join {
    std::atomic<bool>& running;
    std::thread& thread;
    ~Join() {
      running = false;
      thread.join();
    }
  } join{running, drivers};
  std::string failure;
  REQUIRE(robot.wait_until_delivering(10s, failure) == DeviceStatus::ok);
  as::hw::StereoRig& rig = robot.rig();
  as::hw::StereoFrame frame;
  // Grabs until a grab fails or `count` frames came, each after the last; returns the status.
  as::core::Stamp last;
  const auto grab = [&](int count) {
    DeviceStatus status = DeviceStatus::ok;
    for (int i = 0; i < count && (status = rig.grab(frame, 500ms)) == DeviceStatus::ok; ++i) {
      CHECK(frame.stamp > last);
      last = frame.stamp;
    }
    return status;
  };
  REQUIRE(grab(5) == DeviceStatus::ok);

  driver = Driver::repeat;
  const std::uint64_t dropped_before = rig.dropped_out_of_order();
  CHECK(grab(20) == DeviceStatus::ok);  // each stamp once, in order
  CHECK(rig.dropped_out_of_order() > dropped_before);

  driver = Driver::clock_back;  // a pair queued before the jump may still come first
  CHECK(grab(3) == DeviceStatus::too_old);
  driver = Driver::plain;  // the clock set right again: the rig delivers again
  CHECK(grab(5) == DeviceStatus::ok);

  driver = Driver::nan_joint;
  CHECK(grab(3) == DeviceStatus::invalid_reading);
  driver = Driver::plain;
  CHECK(grab(5) == DeviceStatus::ok);
}
