// What grip_demo, train_grip and grip_experiment share: training the pose classifier on the
// simulator's turntable, the grip-training session with the rating oracle, and the operator who
// selects the target (the paper does not say how its target was selected; here a person's part
// is played by a function that looks at the simulator's ground truth: it points the head at the
// object, zooms in so that the object is about 40 pixels wide, and marks the label's centre in
// the left image. The task itself never sees the ground truth).
#pragma once

#include <cstdio>
#include <filesystem>
#include <random>

#include "activesense/activesense.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/rating_oracle.hpp"

namespace demo {

namespace as = activesense;
using namespace std::chrono_literals;

// The classifier's training views: the object on the turntable every `step_deg`, seen by the
// left camera at the task's classification distance and focal length.
inline std::vector<as::classify::TrainingView> turntable_views(const as::sim::WorldParameters& world_parameters,
                                                               const as::task::GrippingTaskParameters& task,
                                                               int step_deg = 10) {
  const as::sim::TurntableView view{task.classification_distance_m, task.classifier_focal_px,
                                    world_parameters.robot.head_in_base_m.z()};
  const int size = 128;
  const cv::Rect box((world_parameters.robot.width - size) / 2, (world_parameters.robot.height - size) / 2, size, size);
  std::vector<as::classify::TrainingView> views;
  // The turntable turned to three places in the room, so that the background behind the object
  // varies, and two lighting gains.
  for (const double table_yaw_deg : {0.0, 120.0, 240.0}) {
    as::sim::WorldParameters p = world_parameters;
    p.object_pose = {0.0, 0.0, as::core::deg_to_rad(table_yaw_deg)};
    p.seed = world_parameters.seed + 1000 + std::uint64_t(table_yaw_deg);
    as::sim::World world(p);
    for (int deg = 0; deg < 360; deg += step_deg) {
      const double pose = as::core::deg_to_rad(double(deg));
      const cv::Mat mask = world.turntable_mask(pose, view, box);
      for (const double gain : {0.9, 1.1}) {
        views.push_back({world.turntable(pose, view, gain)(box).clone(), 1, pose, mask});
      }
    }
  }
  return views;
}

// The operator: points the head at the object and zooms in (with zoom planning; otherwise the
// lenses go to the task's fixed focal length), lets the devices settle, then marks the object's
// centre in the left image with a square the size the task's templates take at that focal
// length and distance.
inline as::task::TargetSelector operator_selection(as::sim::SimRobot& robot,
                                                   const as::task::GrippingTaskParameters& parameters) {
  auto& world = robot.world();
  const auto truth = world.truth();
  robot.head().command(world.head_model().fixate(truth.object_in_head).joints, {}, 10ms);
  const double distance = truth.object_in_head.norm();
  const double focal = parameters.zoom_planning ? std::clamp(40.0 * distance / 0.09, world.lens_model().min_focal_px(),
                                                             world.lens_model().max_focal_px())
                                                : parameters.fixed_focal_px;
  robot.left_lens().command_focal_length(focal, 10ms);
  robot.right_lens().command_focal_length(focal, 10ms);
  as::hw::Frame frame;
  for (int i = 0; i < 75; ++i) robot.left_camera().grab(frame, 10ms);
  const double size = std::clamp(std::round(parameters.template_footprint_m * focal / distance),
                                 double(parameters.min_template_px), double(parameters.tracking.template_px));
  return [&robot, size](const as::hw::StereoFrame& f) -> std::optional<cv::Rect2d> {
    auto& w = robot.world();
    const auto t = w.truth();
    auto k = f.left_lens.intrinsics;
    k.fx = k.fy = t.focal_px[0];
    const auto cameras = w.head_model().cameras(t.joints, k, k);
    const auto p = as::geometry::project(cameras.left, t.object_in_head);
    if (!p.ok()) return std::nullopt;
    return cv::Rect2d(p.pixel.x() - 0.5 * (size - 1.0), p.pixel.y() - 0.5 * (size - 1.0), size, size);
  };
}

// The robot's devices for the task.
inline as::task::TaskDevices devices(as::sim::SimRobot& robot) {
  return {robot.rig(), robot.base(), robot.gripper()};
}

inline as::task::GrippingTaskParameters task_parameters(const as::sim::WorldParameters& world) {
  as::task::GrippingTaskParameters p;
  p.head_in_base_m = world.robot.head_in_base_m;
  return p;
}

// Section 3.1: the robot in front of the object classifies it, moves around it by a random
// amount, and the judge (the rating oracle) rates the result; `trials` times. Returns the learner.
inline as::grip::MonteCarloLearner<double> train_grip(const as::sim::WorldParameters& world_parameters,
                                                      const as::classify::PoseClassifier& classifier, int trials,
                                                      std::uint64_t seed, bool verbose, bool trace = false) {
  as::sim::WorldParameters p = world_parameters;
  p.seed = seed;
  p.robot_start = {-1.5, 0.0, 0.0};
  as::sim::SimRobot robot(p);
  auto parameters = task_parameters(p);
  parameters.training_trials = trials;
  parameters.phase_timeout_s = 120.0;
  as::task::GrippingTask task(devices(robot), classifier, std::nullopt,
                              operator_selection(robot, parameters), parameters);
  std::mt19937_64 judge_rng(seed + 7);
  const as::sim::RatingOracle oracle;
  task.set_training(
      [&]() -> std::optional<int> {
        const int rating = oracle.rate(robot.world(), judge_rng);
        if (verbose) {
          const auto& r = task.report();
          std::printf("  trial %2zu: classified pose %5.1f deg, moved for %6.1f deg: planned pose %5.1f, true %5.1f deg; "
                      "rating %d\n",
                      r.training.size() + 1, as::core::rad_to_deg(r.classified_pose_rad),
                      as::core::rad_to_deg(as::core::wrap_pi(r.planned_action_rad)),
                      as::core::rad_to_deg(as::core::wrap_two_pi(r.classified_pose_rad + r.planned_action_rad)),
                      as::core::rad_to_deg(robot.world().truth().gripper_pose_rad), rating);
        }
        return rating;
      },
      seed);
  if (trace) {
    task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame&) {
      const auto t = robot.world().truth();
      // The estimated axis (tracked surface point plus the nominal radius) against the true one.
      const Eigen::Vector3d q = r.position;
      const double n = std::max(1e-9, std::hypot(q.x(), q.y()));
      const Eigen::Vector3d axis = q + parameters.object_radius_m * Eigen::Vector3d(q.x() / n, q.y() / n, 0.0);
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
    throw std::runtime_error("grip training failed: " + report.failure);
  }
  as::grip::LearnerParameters<double> lp;
  lp.cost.weight = 0.1;
  as::grip::MonteCarloLearner<double> learner(lp);
  for (const auto& step : report.training) learner.add_episode({step});
  learner.choose_width_by_cross_validation(
      {as::core::deg_to_rad(5.0), as::core::deg_to_rad(10.0), as::core::deg_to_rad(15.0), as::core::deg_to_rad(20.0),
       as::core::deg_to_rad(30.0)});
  if (verbose && !report.success) std::printf("  training stopped early: %s\n", report.failure.c_str());
  return learner;
}

}  // namespace demo
