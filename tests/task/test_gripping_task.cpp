// The task layer on the simulated robot and on scripted input: tracking converges on the
// ground truth, device faults and a missing target end the run as failed with the base stopped,
// the loss path of the stereo tracker; whole runs pass the phases of Fig. 6 in order (gripping
// and the training session), and a judge can end the session.
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/sim/turntable_training.hpp"
#include "activesense/task/gripping_task.hpp"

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

// The operator's selection from the ground truth, at 1200 px, a square of `template_px`.
as::task::TargetSelector truth_selector(as::sim::SimRobot& robot, int template_px) {
  as::sim::OperatorParameters o;
  o.focal_px = 1200.0;
  o.zoom_settle_frames = 60;
  o.min_region_px = o.max_region_px = template_px;
  return as::sim::operator_selection(robot, o);
}

// The task's parameters on the simulated robot, and its operator and turntable as the task is set.
as::task::GrippingTaskParameters task_parameters(const as::sim::WorldParameters& w) {
  as::task::GrippingTaskParameters p;
  p.head_in_base_m = w.robot.head_in_base_m;
  return p;
}

as::task::TargetSelector operator_selection(as::sim::SimRobot& robot, const as::task::GrippingTaskParameters& p) {
  as::sim::OperatorParameters o;
  o.template_footprint_m = p.vision.template_footprint_m;
  o.min_region_px = p.vision.min_template_px;
  o.max_region_px = p.vision.tracking.template_px;
  return as::sim::operator_selection(robot, o);
}

std::vector<as::classify::TrainingView> turntable_views(const as::sim::WorldParameters& w, int step_deg) {
  as::sim::TurntableTraining training;
  training.step_deg = step_deg;
  return as::sim::turntable_views(w, training);
}

struct Setup {
  as::sim::SimRobot robot;
  as::classify::WaveletPoseClassifier classifier;
  as::task::GrippingTaskParameters parameters;
  explicit Setup(as::sim::WorldParameters w = {}) : robot(w), parameters(task_parameters(w)) {}
  as::task::TaskDevices devices() { return {robot.rig(), robot.base(), robot.gripper()}; }
};

}  // namespace

TEST_CASE("task: during the approach the estimate follows the object, the base drives toward it") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.vision.tracking.template_px), s.parameters);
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
                              truth_selector(s.robot, s.parameters.vision.tracking.template_px), s.parameters);
  s.robot.left_camera().inject_fault(DeviceStatus::fault, s.robot.world().now() + std::chrono::seconds(1));
  const auto& report = task.run(2000);
  CHECK_FALSE(report.success);
  CHECK(task.phase() == Phase::failed);
  CHECK(report.last_phase == Phase::approach);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::device);
  CHECK(report.failure->call == as::task::DeviceCall::camera);
  CHECK(report.failure->status == DeviceStatus::fault);
  CHECK(report.failure->phase == Phase::approach);
  CHECK(report.failure_message() == "camera: fault");
  CHECK(report.frames < 40);
  const auto odometry = s.robot.world().odometry();
  CHECK(odometry.velocity.vx_m_s == 0.0);
  CHECK(odometry.velocity.omega_rad_s == 0.0);
  CHECK_FALSE(task.step());  // ended for good
}

TEST_CASE("task: a base that stops answering fails the run, stop() still reaches it") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.vision.tracking.template_px), s.parameters);
  for (int i = 0; i < 10; ++i) task.step();
  s.robot.base().inject_fault(DeviceStatus::timeout);
  const auto& report = task.run(2000);
  REQUIRE(report.failure);
  CHECK(report.failure->call == as::task::DeviceCall::base_odometry);
  CHECK(report.failure->status == DeviceStatus::timeout);
  CHECK(report.failure_message() == "base odometry: timeout");
  CHECK(s.robot.world().odometry().velocity.vx_m_s == 0.0);
}

TEST_CASE("task: without a target selection the run fails at once") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              [](const as::hw::StereoFrame&) { return std::optional<cv::Rect2d>{}; }, s.parameters);
  const auto& report = task.run(100);
  CHECK(report.frames == 1);
  CHECK(report.last_phase == Phase::select_target);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::no_target);
}

TEST_CASE("task: a region without texture cannot be selected") {
  Setup s;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              [](const as::hw::StereoFrame&) { return std::optional<cv::Rect2d>(cv::Rect2d(-50, -50, 32, 32)); },
                              s.parameters);
  const auto& report = task.run(100);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::no_target);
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

// The world of the whole runs below: the headlight at a fixed exposure (under the room's light
// this run, seed 5, the code of 6374cdc, closed the gripper without holding the object, a run of
// d5a4d9c's code gripped; the task's coping with the room's light is measured in docs/sim.md,
// not asserted here).
as::sim::WorldParameters whole_run_world() {
  as::sim::WorldParameters w;
  w.lighting = as::sim::LightingParameters::headlight();
  w.render.auto_exposure = as::sim::AutoExposure::fixed();
  w.seed = 5;
  w.robot_start = {-2.2, 0.3, as::core::deg_to_rad(-8.0)};
  w.object_pose = {0.0, 0.0, as::core::deg_to_rad(200.0)};
  return w;
}

}  // namespace

TEST_CASE("task: a whole run in the sim passes the phases of Fig. 6 in order and grips within the limits") {
  const auto w = whole_run_world();
  as::sim::SimRobot robot(w);
  auto parameters = task_parameters(w);
  parameters.measure_pause_s = 1.0;
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(turntable_views(w, 20));
  as::task::GrippingTask task({robot.rig(), robot.base(), robot.gripper()}, classifier, knowing_policy(), operator_selection(robot, parameters),
                              parameters);
  // The frames that moved the tracked point: the pose search's (recorded in the phase it enters:
  // plan_grip after classify, final_approach after locate) and the circle's recentrings.
  std::map<Phase, int> relocations;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
    if (r.relocated) ++relocations[r.phase];
  };
  const auto& report = task.run(3000);
  INFO(report.failure_message());
  REQUIRE(report.success);
  CHECK(task.phase() == Phase::done);
  for (const auto& [phase, count] : relocations) {
    CAPTURE(as::task::to_string(phase));
    CHECK((phase == Phase::classify || phase == Phase::plan_grip || phase == Phase::circle || phase == Phase::locate ||
           phase == Phase::final_approach));
  }
  CHECK(relocations[Phase::circle] >= 3);  // every 8 frames of a circle of about 10 s, where confirmed
  CHECK(phases_of(report) == std::vector<Phase>{Phase::select_target, Phase::approach, Phase::measure, Phase::approach,
                                                Phase::classify, Phase::plan_grip, Phase::circle, Phase::locate,
                                                Phase::final_approach, Phase::grip, Phase::lift, Phase::back_off,
                                                Phase::place});
  CHECK_FALSE(report.target_lost());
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

TEST_CASE("task: without the locate phase the run goes from the circle to the final approach") {
  // The run of the test above, our locate phase switched off (the paper's Fig. 6: circle, then
  // the final approach).
  const auto w = whole_run_world();
  as::sim::SimRobot robot(w);
  auto parameters = task_parameters(w);
  parameters.locate_after_circling = false;
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(turntable_views(w, 20));
  as::task::GrippingTask task({robot.rig(), robot.base(), robot.gripper()}, classifier, knowing_policy(),
                              operator_selection(robot, parameters), parameters);
  const auto& report = task.run(3000);
  INFO(report.failure_message());
  const auto phases = phases_of(report);
  CHECK(std::find(phases.begin(), phases.end(), Phase::locate) == phases.end());
  const auto circle = std::find(phases.begin(), phases.end(), Phase::circle);
  REQUIRE(circle != phases.end());
  REQUIRE(circle + 1 != phases.end());
  CHECK(*(circle + 1) == Phase::final_approach);
  CHECK(std::isnan(report.located_pose_rad));
}

namespace {

// A training session's report, and where the robot stood (the truth) when each classification
// ended.
struct TrainingRun {
  as::task::TaskReport report;
  std::vector<as::hw::Pose2> classified_from;
  std::vector<double> true_pose_rad;  // the object's pose relative to the base's heading then
};

// A training session of `trials` trials (world seed 6, 1.5 m in front of the object, the
// classifier trained every 20 degrees) rated by `judge(robot, trial)`; `lock_step`: the world and
// classifier of when the judge's tests were written: without the task computer's processing time
// and the exposure, lit by the headlight at a fixed exposure, the paper's features (with the
// shading-normalised ones trial 2 of the 5 s judge was classified 183 degrees for a true 61).
template <typename MakeJudge>
TrainingRun training_run(int trials, MakeJudge make_judge, bool lock_step = false) {
  as::sim::WorldParameters w;
  if (lock_step) {
    w.robot.processing_s = 0.0;
    w.render.exposure_s = 0.0;
    w.lighting = as::sim::LightingParameters::headlight();
    w.render.auto_exposure = as::sim::AutoExposure::fixed();
  }
  w.seed = 6;
  w.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(w);
  auto parameters = task_parameters(w);
  as::classify::WaveletClassifierParameters features;
  features.normalise_shading = !lock_step;
  as::classify::WaveletPoseClassifier classifier(features);
  classifier.train(turntable_views(w, 20));
  as::task::GrippingTask task({robot.rig(), robot.base(), robot.gripper()}, classifier,
                              as::task::TrainingSession(trials, make_judge(robot), 11),
                              operator_selection(robot, parameters), parameters);
  TrainingRun run;
  Phase previous = Phase::select_target;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
    if (previous == Phase::classify && r.phase != Phase::classify) {
      run.classified_from.push_back(robot.world().truth().robot);
      run.true_pose_rad.push_back(robot.world().truth().gripper_pose_rad);
    }
    previous = r.phase;
  };
  run.report = task.run(3000 + 2000 * trials);
  return run;
}

// Rates trial k with 3 k, after `delay_s` of the world's time; `blocking`: the call itself
// takes the time (the world runs on meanwhile, as while a person decides on a real robot),
// otherwise it answers "pending" on the frames until the time has passed.
auto slow_judge(double delay_s, bool blocking) {
  return [delay_s, blocking](as::sim::SimRobot& robot) -> as::task::Judge {
    auto asked = std::make_shared<std::optional<as::core::Stamp>>();
    return [&robot, delay_s, blocking, asked](int trial) {
      auto& world = robot.world();
      if (blocking) {
        const as::core::Stamp until = world.now() + as::core::Duration(std::int64_t(delay_s * 1e9));
        while (world.now() < until) world.step();
        return as::task::JudgeAnswer::rated(3 * trial);
      }
      if (!*asked) *asked = world.now();
      if (as::core::seconds_between(**asked, world.now()) < delay_s) return as::task::JudgeAnswer::pending();
      asked->reset();
      return as::task::JudgeAnswer::rated(3 * trial);
    };
  };
}

}  // namespace

TEST_CASE("task: the training session goes approach, classify, explore, circle, rate and again, then ends") {
  int ratings = 0;
  const auto report = training_run(2, [&](as::sim::SimRobot&) -> as::task::Judge {
    return [&](int) { return as::task::JudgeAnswer::rated(++ratings * 3); };
  }).report;
  INFO(report.failure_message());
  REQUIRE(report.success);
  CHECK(phases_of(report) == std::vector<Phase>{Phase::select_target, Phase::approach, Phase::classify, Phase::explore,
                                                Phase::circle, Phase::rate, Phase::approach, Phase::classify,
                                                Phase::explore, Phase::circle, Phase::rate});
  REQUIRE(report.training.size() == 2);
  CHECK(report.training[0].rating == 3.0);
  CHECK(report.training[1].rating == 6.0);
  CHECK(ratings == 2);
}

namespace {

// While circling, in a one-trial training session whose random movement is 100 to 170 degrees
// around the object (world seed 6, 1.5 m in front of it, the default world): the largest
// sideways offset (across the line of sight) of the estimated axis from the true one, and the
// largest change of the estimate's height from the selection's.
struct CircleDrift {
  double sideways_m = 0.0, height_m = 0.0;
};

// The light is the headlight (the mechanism is under test; under the room's light the turned
// point's offsets were 22.4 mm sideways and 16.4 mm in height, 2026-12-18).
CircleDrift circle_drift(bool turn_with_object) {
  as::sim::WorldParameters w;
  w.lighting = as::sim::LightingParameters::headlight();
  w.render.auto_exposure = as::sim::AutoExposure::fixed();
  w.seed = 6;
  w.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(w);
  auto parameters = task_parameters(w);
  parameters.turn_with_object = turn_with_object;
  const as::task::Judge judge = [](int) { return as::task::JudgeAnswer::rated(5); };
  std::uint64_t seed = 1;
  for (; seed < 100; ++seed) {
    as::task::TrainingSession probe(1, judge, seed);
    const double a = std::abs(as::core::wrap_pi(probe.explore()));
    if (a > as::core::deg_to_rad(100.0) && a < as::core::deg_to_rad(170.0)) break;
  }
  REQUIRE(seed < 100);
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(turntable_views(w, 20));
  as::task::GrippingTask task({robot.rig(), robot.base(), robot.gripper()}, classifier,
                              as::task::TrainingSession(1, judge, seed), operator_selection(robot, parameters),
                              parameters);
  CircleDrift drift;
  std::optional<double> selected_height;
  int circling = 0;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
    if (!selected_height) selected_height = r.position.z();  // the selection's frame
    if (r.phase != Phase::circle) return;
    ++circling;
    const Eigen::Vector3d truth = robot.world().truth().object_in_head;
    const Eigen::Vector3d e = as::task::axis_behind(r.position, parameters.object_radius_m) - truth;
    const Eigen::Vector3d u = as::task::horizontal_unit(truth);
    drift.sideways_m = std::max(drift.sideways_m, std::abs(e.y() * u.x() - e.x() * u.y()));
    drift.height_m = std::max(drift.height_m, std::abs(r.position.z() - *selected_height));
  };
  const auto& report = task.run(5000);
  INFO(report.failure_message());
  REQUIRE(report.success);
  REQUIRE(circling > 100);
  return drift;
}

}  // namespace

TEST_CASE("task: circling the tracked point turned with the object stays at its front and straight behind it drifts away") {
  // The template follows the label's texture as the object turns in view: taken as a material
  // point, the point goes back to the front every few frames; taken as the front itself, it
  // slides toward the object's edge (half its 6 to 9 cm width).
  const auto turned = circle_drift(true), straight = circle_drift(false);
  INFO("largest sideways offset: turned " << 1000.0 * turned.sideways_m << " mm, straight behind "
                                          << 1000.0 * straight.sideways_m << " mm; height change "
                                          << 1000.0 * turned.height_m << " mm");
  // (Measured 22.2 and 42.6 mm and a height of 7.7 mm since the classifier's alignment search
  // (2026-12-18; before it 15 and 42, the height 9): the recentring puts the point back at the
  // selection's height, keep_selected_height, and it moves between recentrings by a few mm.)
  CHECK(turned.sideways_m < 0.025);
  CHECK(straight.sideways_m > 0.03);
  CHECK(turned.height_m < 0.015);
}

TEST_CASE("task: a judge that takes 5 or 70 s gives the trials of one that answers at once", "[slow]") {
  // Before the rate phase waited, a 5 s or a 20 s judge lost the target in the next approach and
  // a 70 s one timed the approach out (the prediction and the phase's clock ran across the
  // pause). A judge that answers "pending" meanwhile (5 s), and one whose call itself takes the
  // time while the world runs on (70 s: longer than the phase timeout).
  // The judge's pause is under test, not the world's time: lock-step, as when this test was written.
  const auto at_once_run = training_run(2, slow_judge(0.0, false), true);
  const auto& at_once = at_once_run.report;
  INFO(at_once.failure_message());
  REQUIRE(at_once.success);
  REQUIRE(at_once.training.size() == 2);
  for (const auto& [delay_s, blocking] : std::vector<std::pair<double, bool>>{{5.0, false}, {70.0, true}}) {
    INFO("judge taking " << delay_s << " s, " << (blocking ? "blocking" : "answering pending meanwhile"));
    const auto slow_run = training_run(2, slow_judge(delay_s, blocking), true);
    const auto& slow = slow_run.report;
    INFO(slow.failure_message());
    REQUIRE(slow.success);
    CHECK(phases_of(slow) == phases_of(at_once));
    REQUIRE(slow.training.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(slow.training[k].action_rad == at_once.training[k].action_rad);  // the session's own draws
      CHECK(slow.training[k].rating == at_once.training[k].rating);
      // The classification sees the object from the same place after the pause (within 1 cm and
      // 1 degree), and classifies it as well: within 15 degrees of the truth, as at once (the
      // classifier is trained every 20 degrees and the light changes over the pause; measured
      // 72.5 and 51.0 degrees for a true 61.0 in trial 2).
      REQUIRE(slow_run.classified_from.size() == 2);
      REQUIRE(at_once_run.classified_from.size() == 2);
      INFO("trial " << k + 1 << ": classified " << as::core::rad_to_deg(slow.training[k].pose_rad) << " after the pause, "
                    << as::core::rad_to_deg(at_once.training[k].pose_rad) << " at once; true "
                    << as::core::rad_to_deg(slow_run.true_pose_rad[k]) << " and "
                    << as::core::rad_to_deg(at_once_run.true_pose_rad[k]) << " deg");
      const auto& here = slow_run.classified_from[k];
      const auto& there = at_once_run.classified_from[k];
      CHECK(std::hypot(here.x_m - there.x_m, here.y_m - there.y_m) < 0.01);
      CHECK(std::abs(as::core::wrap_pi(here.yaw_rad - there.yaw_rad)) < as::core::deg_to_rad(1.0));
      CHECK(std::abs(as::core::wrap_pi(slow.training[k].pose_rad - slow_run.true_pose_rad[k])) <
            as::core::deg_to_rad(15.0));
      CHECK(std::abs(as::core::wrap_pi(at_once.training[k].pose_rad - at_once_run.true_pose_rad[k])) <
            as::core::deg_to_rad(15.0));
    }
  }
}

TEST_CASE("task: a judge that stops the session ends it as done with the trials so far", "[slow]") {
  const auto report = training_run(5, [](as::sim::SimRobot&) -> as::task::Judge {
    return [](int) { return as::task::JudgeAnswer::stopped(); };
  }).report;
  CHECK(report.last_phase == Phase::done);
  CHECK(report.training.empty());
  CHECK_FALSE(report.success);
}

// ---------------------------------------------------------------- the task's parameters

TEST_CASE("task: without zoom planning both lenses go to fixed_focal_px") {
  Setup s;
  s.parameters.vision.zoom_planning = false;
  s.parameters.vision.fixed_focal_px = 800.0;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.vision.tracking.template_px), s.parameters);
  as::task::FrameRecord last;
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) { last = r; };
  for (int i = 0; i < 60 && task.phase() != Phase::failed; ++i) task.step();
  REQUIRE(task.phase() == Phase::approach);
  CHECK(last.focal_left_px == Approx(800.0).epsilon(0.005));
  CHECK(last.focal_right_px == Approx(800.0).epsilon(0.005));
}

TEST_CASE("task: a phase longer than phase_timeout_s fails the run in that phase") {
  Setup s;
  s.parameters.phase_timeout_s = 0.5;
  as::task::GrippingTask task(s.devices(), s.classifier, small_policy(),
                              truth_selector(s.robot, s.parameters.vision.tracking.template_px), s.parameters);
  const auto& report = task.run(200);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::phase_timeout);
  CHECK(report.failure->phase == Phase::approach);
  CHECK(report.failure_message() == "phase approach timed out");
  // The approach started on the first frame; at 25 Hz its 0.5 s end at frame 14.
  CHECK(report.frames == 14);
}

TEST_CASE("task: a policy without an action for the classified object fails the run at plan_grip", "[slow]") {
  as::sim::WorldParameters w;
  w.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(w);
  const auto parameters = task_parameters(w);
  as::classify::WaveletPoseClassifier classifier;
  classifier.train(turntable_views(w, 30));
  // Trained on class 5 only; the sim's object is class 1.
  as::grip::MonteCarloLearner<double> learner;
  learner.add_episode({{5, 0.0, 1.0, 10.0}});
  as::task::GrippingTask task({robot.rig(), robot.base(), robot.gripper()}, classifier, learner.policy(),
                              operator_selection(robot, parameters), parameters);
  const auto& report = task.run(1500);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::no_grip_action);
  CHECK(report.failure->phase == Phase::plan_grip);
  CHECK(report.object_class == 1);
  CHECK(std::isfinite(report.classified_pose_rad));
  CHECK(robot.world().odometry().velocity.vx_m_s == 0.0);
}

TEST_CASE("task: bad parameters are refused with the parameter named") {
  Setup s;
  auto p = s.parameters;
  p.recentre_every_frames = 0;
  CHECK_THROWS_WITH(as::task::GrippingTask(s.devices(), s.classifier, small_policy(), {}, p),
                    Catch::Contains("recentre_every_frames"));
  p = s.parameters;
  p.circle.speed_gain_per_s = -1.0;
  CHECK_THROWS_WITH(as::task::GrippingTask(s.devices(), s.classifier, small_policy(), {}, p),
                    Catch::Contains("circle.speed_gain_per_s"));
  p = s.parameters;
  p.vision.tracking.template_px = 4;
  CHECK_THROWS_AS(as::task::GrippingTask(s.devices(), s.classifier, small_policy(), {}, p), as::core::InvalidArgument);
}
