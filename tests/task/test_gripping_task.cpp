// The task layer on the simulated robot and on scripted input: tracking converges on the
// ground truth, device faults and a missing target end the run as failed with the base stopped,
// the loss path of the stereo tracker; whole runs pass the phases of Fig. 6 in order (gripping
// and the training session), and a judge can end the session.
#include <catch2/catch.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/task/gripping_task.hpp"
#include "grip_common.hpp"  // examples/: the turntable training views and the operator's selection

namespace as = activesense;
using as::hw::DeviceStatus;
using as::task::Phase;
using namespace std::chrono_literals;

namespace {

// A policy from a handful of one-step episodes (what it decides does not matter here).
as::grip::GripPolicy<double> small_policy() {
  as::grip::MonteCarloLearner<double> learner;
  for (int deg = 0; deg < 360; deg += 30) {
    learner.add_episode({{1, 0.0, as::core::deg_to_rad(double(deg)), deg == 90 ? 10.0 : 2.0}});
  }
  return learner.policy();
}

// The operator's selection from the ground truth (examples/grip_common.hpp does the same).
as::task::TargetSelector truth_selector(as::sim::SimRobot& robot, int template_px) {
  auto& world = robot.world();
  robot.head().command(world.head_model().fixate(world.truth().object_in_head).joints, {}, 10ms);
  robot.left_lens().command_focal_length(1200.0, 10ms);
  robot.right_lens().command_focal_length(1200.0, 10ms);
  as::hw::Frame frame;
  for (int i = 0; i < 60; ++i) robot.left_camera().grab(frame, 10ms);
  return [&robot, template_px](const as::hw::StereoFrame& f) -> std::optional<cv::Rect2d> {
    const auto t = robot.world().truth();
    auto k = f.left_lens.intrinsics;
    k.fx = k.fy = t.focal_px[0];
    const auto p = as::geometry::project(robot.world().head_model().cameras(t.joints, k, k).left, t.object_in_head);
    const double s = template_px;
    return cv::Rect2d(p.pixel.x() - 0.5 * (s - 1.0), p.pixel.y() - 0.5 * (s - 1.0), s, s);
  };
}

struct Setup {
  as::sim::SimRobot robot;
  as::classify::WaveletPoseClassifier classifier;
  as::task::GrippingTaskParameters parameters;
  explicit Setup(as::sim::WorldParameters w = {}) : robot(w) { parameters.head_in_base_m = w.robot.head_in_base_m; }
  as::task::TaskDevices devices() { return {robot.rig(), robot.base(), robot.gripper()}; }
};

}  // namespace

TEST_CASE("task: during the approach the estimate follows the object, the base drives toward it") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.tracking.template_px), s.parameters);
  std::vector<double> errors;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
    if (r.phase != Phase::approach || r.target == as::task::TargetStatus::not_initialised) return;  // the selection frame
    CHECK(r.target == as::task::TargetStatus::stereo);
    // The tracked point is on the object's surface, up to its semi-axes (3 and 4.5 cm) from the
    // centre the truth names.
    errors.push_back((r.position - s.robot.world().truth().object_in_head).norm());
  };
  const double start = s.robot.world().truth().object_in_head.norm();
  for (int i = 0; i < 75 && task.phase() != Phase::failed; ++i) task.step();
  REQUIRE(task.phase() == Phase::approach);
  REQUIRE(errors.size() > 50);
  for (std::size_t i = 10; i < errors.size(); ++i) CHECK(errors[i] < 0.06);
  CHECK(s.robot.world().truth().object_in_head.norm() < start - 0.1);
}

TEST_CASE("task: a camera fault mid-run fails the run, reports it and stops the base") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.tracking.template_px), s.parameters);
  s.robot.left_camera().inject_fault(DeviceStatus::fault, s.robot.world().now() + std::chrono::seconds(1));
  const auto& report = task.run(2000);
  CHECK_FALSE(report.success);
  CHECK(task.phase() == Phase::failed);
  CHECK(report.last_phase == Phase::approach);
  CHECK_THAT(report.failure, Catch::Contains("camera: fault"));
  CHECK(report.frames < 40);
  const auto odometry = s.robot.world().odometry();
  CHECK(odometry.velocity.vx_m_s == 0.0);
  CHECK(odometry.velocity.omega_rad_s == 0.0);
  CHECK_FALSE(task.step());  // ended for good
}

TEST_CASE("task: a base that stops answering fails the run, stop() still reaches it") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.tracking.template_px), s.parameters);
  for (int i = 0; i < 10; ++i) task.step();
  s.robot.base().inject_fault(DeviceStatus::timeout);
  const auto& report = task.run(2000);
  CHECK_THAT(report.failure, Catch::Contains("base odometry: timeout"));
  CHECK(s.robot.world().odometry().velocity.vx_m_s == 0.0);
}

TEST_CASE("task: without a target selection the run fails at once") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              [](const as::hw::StereoFrame&) { return std::optional<cv::Rect2d>{}; }, s.parameters);
  const auto& report = task.run(100);
  CHECK(report.frames == 1);
  CHECK(report.last_phase == Phase::select_target);
  CHECK_THAT(report.failure, Catch::Contains("no target"));
}

TEST_CASE("task: a region without texture cannot be selected") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              [](const as::hw::StereoFrame&) { return std::optional<cv::Rect2d>(cv::Rect2d(-50, -50, 32, 32)); },
                              s.parameters);
  CHECK_THAT(task.run(100).failure, Catch::Contains("no target"));
}

TEST_CASE("task: the stereo tracker reports a target that vanished as lost after its frame count") {
  as::sim::SimRobot robot({});
  auto selector = truth_selector(robot, 32);
  as::hw::StereoFrame frame;
  REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
  as::task::StereoTargetTracker tracker;
  const auto left = selector(frame);
  REQUIRE(left);
  // The right region from the same truth: the head fixates the object, so it is near the centre.
  const auto t = robot.world().truth();
  auto k = frame.right_lens.intrinsics;
  k.fx = k.fy = t.focal_px[1];
  const auto p = as::geometry::project(robot.world().head_model().cameras(t.joints, k, k).right, t.object_in_head);
  REQUIRE(tracker.initialise(frame, robot.head().geometry(), *left, cv::Rect2d(p.pixel.x() - 15.5, p.pixel.y() - 15.5, 32, 32)));
  // Blank frames: nothing to track.
  as::hw::StereoFrame blank = frame;
  int lost_at = -1;
  for (int i = 1; i <= 20 && lost_at < 0; ++i) {
    blank.left = cv::Mat(480, 640, CV_8U, cv::Scalar(128));
    blank.right = cv::Mat(480, 640, CV_8U, cv::Scalar(128));
    blank.stamp = frame.stamp + std::chrono::milliseconds(40 * i);
    const auto o = tracker.update(blank, robot.head().geometry());
    CHECK(o.position.allFinite());
    if (o.status == as::task::TargetStatus::lost) lost_at = i;
  }
  CHECK(lost_at == tracker.parameters().lost_after_frames);
}

// ---------------------------------------------------------------- whole runs, phase by phase

namespace {

// A policy that knows the object's grip poses (90 and 270 degrees): every classified pose gets
// the rating 10 for the action that reaches the nearer one, 0 for the others. The learning is
// tested in tests/grip; here the phases are.
as::grip::GripPolicy<double> knowing_policy() {
  as::grip::MonteCarloLearner<double> learner;
  for (int pose = 0; pose < 360; pose += 15) {
    const double p = as::core::deg_to_rad(double(pose));
    for (int action = 0; action < 360; action += 15) {
      const double a = as::core::deg_to_rad(double(action));
      const double miss = std::min(std::abs(as::core::wrap_pi(p + a - as::core::deg_to_rad(90.0))),
                                   std::abs(as::core::wrap_pi(p + a - as::core::deg_to_rad(270.0))));
      learner.add_episode({{1, p, a, miss < as::core::deg_to_rad(8.0) ? 10.0 : 0.0}});
    }
  }
  return learner.policy();
}

std::vector<Phase> phases_of(const as::task::TaskReport& report) {
  std::vector<Phase> out;
  for (const auto& span : report.phases) out.push_back(span.phase);
  return out;
}

}  // namespace

TEST_CASE("task: a whole run in the sim passes the phases of Fig. 6 in order and grips within the limits") {
  as::sim::WorldParameters w;
  w.seed = 5;
  w.robot_start = {-2.2, 0.3, as::core::deg_to_rad(-8.0)};
  w.object_pose = {0.0, 0.0, as::core::deg_to_rad(200.0)};
  as::sim::SimRobot robot(w);
  auto parameters = demo::task_parameters(w);
  parameters.measure_pause_s = 1.0;
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(demo::turntable_views(w, parameters, 20));
  as::task::GrippingTask task(demo::devices(robot), classifier, knowing_policy(), demo::operator_selection(robot, parameters),
                              parameters);
  const auto& report = task.run(3000);
  INFO(report.failure);
  REQUIRE(report.success);
  CHECK(task.phase() == Phase::done);
  CHECK(phases_of(report) == std::vector<Phase>{Phase::select_target, Phase::approach, Phase::measure, Phase::approach,
                                                Phase::classify, Phase::plan_grip, Phase::circle, Phase::locate,
                                                Phase::final_approach, Phase::grip, Phase::lift, Phase::back_off,
                                                Phase::place});
  CHECK_FALSE(report.target_lost);
  // The measure phase averaged about 1 s of frames at 25 Hz.
  CHECK(report.measured_frames >= 24);
  CHECK(report.measured_frames <= 27);
  CHECK(std::isfinite(report.measured_distance_m));
  const auto truth = robot.world().truth();
  CHECK(report.gripper.holding == false);  // opened again on the floor
  CHECK(truth.object_world.z() < w.object.stand_height_m);  // placed on the floor
  // The classification and the final orientation (the paper's limits: 20 degrees).
  CHECK(std::isfinite(report.classified_pose_rad));
  CHECK(std::isfinite(report.located_pose_rad));
  const double planned = report.classified_pose_rad + report.planned_action_rad;
  CHECK(std::min(std::abs(as::core::wrap_pi(planned - as::core::deg_to_rad(90.0))),
                 std::abs(as::core::wrap_pi(planned - as::core::deg_to_rad(270.0)))) < as::core::deg_to_rad(10.0));
  // (The sim's gripper holds only from within 20 degrees of a grip pose: success means within.)
  // The base stands at the end.
  CHECK(robot.world().odometry().velocity.vx_m_s == 0.0);
}

TEST_CASE("task: the training session goes approach, classify, explore, circle, rate and again, then ends") {
  as::sim::WorldParameters w;
  w.seed = 6;
  w.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(w);
  auto parameters = demo::task_parameters(w);
  parameters.training_trials = 2;
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(demo::turntable_views(w, parameters, 20));
  as::task::GrippingTask task(demo::devices(robot), classifier, std::nullopt, demo::operator_selection(robot, parameters),
                              parameters);
  int ratings = 0;
  task.set_training([&]() -> std::optional<int> { return ++ratings * 3; }, 11);
  const auto& report = task.run(3000);
  INFO(report.failure);
  REQUIRE(report.success);
  CHECK(phases_of(report) == std::vector<Phase>{Phase::select_target, Phase::approach, Phase::classify, Phase::explore,
                                                Phase::circle, Phase::rate, Phase::approach, Phase::classify,
                                                Phase::explore, Phase::circle, Phase::rate});
  REQUIRE(report.training.size() == 2);
  CHECK(report.training[0].rating == 3.0);
  CHECK(report.training[1].rating == 6.0);
  CHECK(ratings == 2);
}

TEST_CASE("task: a judge that stops the session ends it as done with the trials so far") {
  as::sim::WorldParameters w;
  w.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(w);
  auto parameters = demo::task_parameters(w);
  parameters.training_trials = 5;
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(demo::turntable_views(w, parameters, 30));
  as::task::GrippingTask task(demo::devices(robot), classifier, std::nullopt, demo::operator_selection(robot, parameters),
                              parameters);
  task.set_training([]() -> std::optional<int> { return std::nullopt; }, 1);
  const auto& report = task.run(3000);
  CHECK(task.phase() == Phase::done);
  CHECK(report.training.empty());
  CHECK_FALSE(report.success);
}
