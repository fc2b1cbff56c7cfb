// What grip_demo, train_grip and grip_experiment share: the task's parameters on the simulated
// robot, its turntable training and operator (sim::turntable_views, sim::operator_selection) as
// the task is set, and the grip-training session rated by the rating oracle. Only these programs
// include it.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "activesense/activesense.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/sim/rating_oracle.hpp"
#include "activesense/sim/turntable_training.hpp"

namespace demo {

namespace as = activesense;
using namespace std::chrono_literals;

// The classifier's training views on the simulator's turntable, at the task's classification
// distance and focal length.
inline std::vector<as::classify::TrainingView> turntable_views(const as::sim::WorldParameters& world_parameters,
                                                               const as::task::GrippingTaskParameters& task,
                                                               int step_deg = 10) {
  as::sim::TurntableTraining training;
  training.distance_m = task.classification_distance_m;
  training.focal_px = task.classifier_focal_px;
  training.step_deg = step_deg;
  return as::sim::turntable_views(world_parameters, training);
}

// The operator, zooming as the task will (zoom planning, or the task's fixed focal length), and
// marking a region of the size of the task's templates.
// `ideal_click`: the operator clicks without error (the world's other parts stay as they are).
inline as::sim::OperatorParameters operator_parameters(const as::task::GrippingTaskParameters& parameters,
                                                       bool ideal_click = false) {
  as::sim::OperatorParameters o;
  if (ideal_click) o.click_position_sd_px = o.click_size_sd = 0.0;
  if (!parameters.vision.zoom_planning) o.focal_px = parameters.vision.fixed_focal_px;
  o.template_footprint_m = parameters.vision.template_footprint_m;
  o.min_region_px = parameters.vision.min_template_px;
  o.max_region_px = parameters.vision.tracking.template_px;
  return o;
}

inline as::task::TargetSelector operator_selection(as::sim::SimRobot& robot,
                                                   const as::task::GrippingTaskParameters& parameters,
                                                   bool ideal_click = false) {
  return as::sim::operator_selection(robot, operator_parameters(parameters, ideal_click));
}

// The help of the programs' `--processing-s` (sim::RobotParameters::processing_s).
inline constexpr const char* processing_help =
    "the task computer's time per frame: its commands act that much later, frames meanwhile are dropped "
    "(0.16: the paper's 6 estimates per second)";

// The parts of the simulated world a program makes ideal (`--ideal head,lens,time,operator,judge`),
// to tell what the world costs from what the method does (docs/sim.md): the head's and lenses'
// calibration error, the task computer's processing time and the exposure's motion blur, the
// operator's click error, the judge's noise, biases and wrong ratings.
struct IdealParts {
  bool head = false, lens = false, time = false, click = false, judge = false;

  static constexpr const char* help =
      "parts of the world made ideal: head and lens (no calibration error), time (lock-step: no processing time, "
      "no motion blur), operator (no click error), judge (the oracle without noise, biases or wrong ratings)";
  static std::vector<std::string> names() { return {"head", "lens", "time", "operator", "judge"}; }

  static IdealParts from(const std::vector<std::string>& parts) {
    const auto has = [&](const char* part) { return std::find(parts.begin(), parts.end(), part) != parts.end(); };
    return {has("head"), has("lens"), has("time"), has("operator"), has("judge")};
  }
  void apply(as::sim::WorldParameters& world) const {
    if (head) world.head_error = as::sim::HeadCalibrationError::ideal();
    if (lens) world.lens_error = as::sim::LensCalibrationError::ideal();
    if (time) {
      world.robot.processing_s = 0.0;
      world.render.exposure_s = 0.0;
    }
  }
  as::sim::RatingOracleParameters judge_parameters() const {
    return judge ? as::sim::RatingOracleParameters::ideal() : as::sim::RatingOracleParameters{};
  }
};

// Our additions beyond the paper's method that a program can switch off (`--without ...`; `all`
// switches off every one of these: the paper's method but for the additions without a switch
// here, such as the locate phase and the re-take after one-camera frames), for the ablations;
// docs/paper_map.md lists them with their parameters.
struct Without {
  bool confirm = false, height = false, turn = false, recentre = false, refresh = false, search = false,
       texture = false, visibility = false;

  static constexpr const char* help =
      "our additions switched off (all: every one of these): confirm (relocations confirmed by the right image), "
      "height (relocations at the selected height), turn (the circle's recentring with the turned surface point), "
      "recentre (the templates re-taken while circling), refresh "
      "(templates re-taken when their match drops), search (the classification searched over shifts), texture "
      "(the zoom's texture limit), visibility (the zoom's visibility floor)";
  static std::vector<std::string> names() {
    return {"all", "confirm", "height", "turn", "recentre", "refresh", "search", "texture", "visibility"};
  }

  static Without from(const std::vector<std::string>& parts) {
    const auto has = [&](const char* part) {
      return std::find(parts.begin(), parts.end(), part) != parts.end() ||
             std::find(parts.begin(), parts.end(), "all") != parts.end();
    };
    return {has("confirm"), has("height"),  has("turn"),    has("recentre"),
            has("refresh"), has("search"), has("texture"), has("visibility")};
  }
  void apply(as::task::GrippingTaskParameters& p) const {
    if (confirm) p.confirm_relocation = false;
    if (height) {
      p.keep_selected_height = false;
      p.pose_search.reach_y_px = as::task::PoseSearchParameters{}.reach_y_px;  // the drifted height searched too
    }
    if (turn) p.turn_with_object = false;
    if (recentre) p.recentre_while_circling = false;
    if (refresh) p.vision.tracking.refresh_zncc = -1.0f;  // a correlation is never below -1
    if (search) p.pose_search = {0, 0};
    if (texture) p.vision.texture_limit = false;
    if (visibility) p.vision.planner.min_visibility = 0.0;
  }
};

// The robot's devices for the task.
inline as::task::TaskDevices devices(as::sim::SimRobot& robot) {
  return {robot.rig(), robot.base(), robot.gripper()};
}

inline as::task::GrippingTaskParameters task_parameters(const as::sim::WorldParameters& world,
                                                        const Without& without = {}) {
  as::task::GrippingTaskParameters p;
  p.head_in_base_m = world.robot.head_in_base_m;
  without.apply(p);
  return p;
}

// Section 3.1: the robot in front of the object classifies it, moves around it by a random
// amount, and the judge (the rating oracle, one session's) rates the result; `trials` times.
// Returns the learner.
inline as::grip::MonteCarloLearner<double> train_grip(const as::sim::WorldParameters& world_parameters,
                                                      const as::classify::PoseClassifier& classifier, int trials,
                                                      std::uint64_t seed, bool verbose, bool trace = false,
                                                      const as::sim::RatingOracleParameters& judge_parameters = {},
                                                      bool ideal_click = false, const Without& without = {}) {
  as::sim::WorldParameters p = world_parameters;
  p.seed = seed;
  p.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(p);
  auto parameters = task_parameters(p, without);
  parameters.phase_timeout_s = 120.0;
  std::mt19937_64 judge_rng(seed + 7);
  const as::sim::RatingOracle oracle(judge_parameters, judge_rng);
  const as::task::GrippingTask* running = nullptr;
  const as::task::Judge judge = [&](int) {
    const int rating = oracle.rate(robot.world(), judge_rng);
    if (verbose) {
      const auto& r = running->report();
      std::printf("  trial %2zu: classified pose %5.1f deg, moved for %6.1f deg: planned pose %5.1f, true %5.1f deg; "
                  "rating %d\n",
                  r.training.size() + 1, as::core::rad_to_deg(r.classified_pose_rad),
                  as::core::rad_to_deg(as::core::wrap_pi(r.planned_action_rad)),
                  as::core::rad_to_deg(as::core::wrap_two_pi(r.classified_pose_rad + r.planned_action_rad)),
                  as::core::rad_to_deg(robot.world().truth().gripper_pose_rad), rating);
    }
    return as::task::JudgeAnswer::rated(rating);
  };
  as::task::GrippingTask task(devices(robot), classifier, as::task::TrainingSession(trials, judge, seed),
                              operator_selection(robot, parameters, ideal_click), parameters);
  running = &task;
  if (trace) {
    task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
      const auto t = robot.world().truth();
      // The estimated axis (tracked surface point plus the nominal radius) against the true one.
      const Eigen::Vector3d axis = as::task::axis_behind(r.position, parameters.object_radius_m);
      const Eigen::Vector3d e = 1000.0 * (axis - t.object_in_head);
      std::printf("%6.2f %-12s %-8s d %.3f (true %.3f) fL %.0f fR %.0f axis err (%.0f,%.0f,%.0f) mm L(%.1f,%.1f)%d "
                  "R(%.1f,%.1f)%d\n",
                  r.stamp.seconds(), as::task::to_string(r.phase), as::task::to_string(r.target), r.distance_m,
                  std::hypot(t.object_in_head.x(), t.object_in_head.y()), r.focal_left_px, r.focal_right_px, e.x(),
                  e.y(), e.z(), r.image_position[0].x(), r.image_position[0].y(), int(r.tracking[0]),
                  r.image_position[1].x(), r.image_position[1].y(), int(r.tracking[1]));
    };
  }
  const auto& report = task.run();
  if (report.training.empty()) {
    throw std::runtime_error("grip training failed: " + report.failure_message());
  }
  if (verbose && !report.success) std::printf("  training stopped early: %s\n", report.failure_message().c_str());
  return as::grip::learn_from_trials(report.training);
}

}  // namespace demo
