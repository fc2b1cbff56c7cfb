// grip_demo: the project's main job. In the simulated world: trains the pose classifier on the
// sim's turntable and the grip planner with the rating oracle (or loads both from --models),
// then runs one complete gripping run (the paper's Fig. 6) and reports it: progress while it
// runs, a summary at the end, and a report folder with pictures (--out).
//
//   grip_demo [--seed N] [--object bottle|can|flask] [--start x,y,yaw_deg] [--object-yaw-deg D] [--fixed-zoom]
//             [--trials N] [--models DIR] [--out DIR] [--record DIR] [--trace] [--processing-s S]
//             [--ideal head,lens,time,light,operator,judge,bodies] [--without confirm,height,...|all]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "activesense/replay/recorder.hpp"
#include "grip_common.hpp"
#include "grip_report.hpp"
#include "program.hpp"

namespace as = activesense;
namespace fs = std::filesystem;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"The simulated gripping demo (the paper's section 3 in one run)"};
  std::uint64_t seed = 1;
  std::vector<double> start{-2.6, 0.5, -5.0};
  double object_yaw_deg = 30.0;
  bool fixed_zoom = false, trace = false;
  int trials = 30;
  std::string models, out = "grip_demo_report", record;
  app.add_option("--seed", seed, "random seed of the world");
  app.add_option("--start", start, "the robot's start pose x_m,y_m,yaw_deg (the object is at the origin)")
      ->delimiter(',')->expected(3);
  app.add_option("--object-yaw-deg", object_yaw_deg, "the object's rotation in the world");
  app.add_flag("--fixed-zoom", fixed_zoom, "a fixed focal length instead of the zoom planning of eq. (5)");
  app.add_option("--trials", trials, "grip-training trials (section 3.1)")->check(CLI::Range(4, 400));
  app.add_option("--models", models, "folder to load the trained models from, or to save them to");
  app.add_option("--out", out, "the report folder");
  app.add_option("--record", record,
                 "record the gripping run's devices into this new run folder (docs/replay.md; replay_info reads it)");
  app.add_flag("--trace", trace, "print every frame: phase, estimate, focal lengths, tracker positions, joints");
  demo::WorldOptions options;
  options.add_to(app);
  if (const auto status = program::parse(app, argc, argv)) return *status;
  const auto wall_start = std::chrono::steady_clock::now();

  as::sim::WorldParameters world;
  world.seed = seed;
  world.robot_start = {start[0], start[1], as::core::deg_to_rad(start[2])};
  world.object_pose = {0.0, 0.0, as::core::deg_to_rad(object_yaw_deg)};
  options.apply(world);
  const auto ideal_parts = options.ideal();
  const auto without = options.without();
  auto parameters = demo::task_parameters(world, without);
  parameters.vision.zoom_planning = !fixed_zoom;
  fs::create_directories(out);

  // 1. The pose classifier, trained on the turntable, and 2. the grip planner, trained with the
  // rating oracle (the paper's section 3.1); loaded from --models when trained there alike.
  const demo::TrainedModels trained = demo::load_or_train(
      models, demo::training_settings(world, trials, seed + 100, options),
      [&](as::classify::WaveletPoseClassifier& c) {
        const std::size_t views = demo::train_classifier(c, world, parameters, without);
        const as::sim::TurntableTraining turntable;
        std::printf("classifier: trained on %zu turntable views (%zu objects, every 10 degrees, %zu turns of the table, "
                    "%zu gains)\n",
                    views, as::sim::object_catalogue().size(), turntable.table_yaws_deg.size(), turntable.gains.size());
      },
      [&](const as::classify::WaveletPoseClassifier& c) {
        std::printf("grip planner: training, %d trials rated by the oracle\n", trials);
        return demo::train_grip(world, c, trials, seed + 100, true, trace, ideal_parts.judge_parameters(),
                                ideal_parts.click, without, options.training_restarts);
      });
  const auto& classifier = trained.classifier;
  const auto& learner = trained.learner;
  std::printf("grip planner: kernel width %.1f deg\n", as::core::rad_to_deg(learner.parameters().kernel.width_rad));

  // 3. The gripping run.
  as::sim::SimRobot robot(world);
  // --record: every device call of the run, with its result, into a run folder (the frames as PNG).
  std::optional<as::replay::RunWriter> writer;
  std::optional<as::replay::RecordingRobot> recording;
  if (!record.empty()) {
    writer.emplace(record, std::map<std::string, std::string>{{"program", "grip_demo"},
                                                              {"seed", std::to_string(seed)},
                                                              {"object", options.object_names[0]},
                                                              {"fixed_zoom", fixed_zoom ? "true" : "false"}});
    recording.emplace(robot.rig(), robot.base(), robot.gripper(), *writer);
    if (const auto status = recording->bring_up(); status != as::hw::DeviceStatus::ok) {
      throw std::runtime_error("the recorded devices did not come up: " + std::string(as::hw::to_string(status)));
    }
  }
  const as::task::TaskDevices devices =
      recording ? as::task::TaskDevices{recording->rig(), recording->base(), recording->gripper()} : demo::devices(robot);
  as::task::GrippingTask task(devices, classifier, learner.policy(),
                              demo::operator_selection(robot, parameters, ideal_parts.click), parameters);
  demo::RunRecorder recorder(robot.world(), out);
  task.on_frame = [&](const as::task::FrameRecord& r, const as::hw::StereoFrame& frame) {
    recorder.add(r, frame);
    if (trace) {
      const auto t = robot.world().truth();
      std::printf("%6.2f %-12s %-8s d %.3f fL %.0f fR %.0f L(%.1f,%.1f)%d R(%.1f,%.1f)%d tilt %.1f vl %.1f vr %.1f\n",
                  r.stamp.seconds(), as::task::to_string(r.phase), as::task::to_string(r.target), r.distance_m,
                  r.focal_left_px, r.focal_right_px, r.image_position[0].x(), r.image_position[0].y(), int(r.tracking[0]),
                  r.image_position[1].x(), r.image_position[1].y(), int(r.tracking[1]), as::core::rad_to_deg(t.joints.tilt_rad),
                  as::core::rad_to_deg(t.joints.vergence_left_rad), as::core::rad_to_deg(t.joints.vergence_right_rad));
    }
    if (r.stamp.ns() % 1'000'000'000 < 40'000'000) {
      std::printf("t %6.2f s  %-14s  distance %5.2f m  sd %5.1f mm  focal L/R %5.0f/%5.0f px  %s\n",
                  r.stamp.seconds(), as::task::to_string(r.phase), r.distance_m, 1000.0 * r.position_sd_m,
                  r.focal_left_px, r.focal_right_px, as::task::to_string(r.target));
    }
  };
  const auto& report = task.run();
  const auto truth = robot.world().truth();
  recorder.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const auto& object = robot.world().parameters().object;
  demo::print_summary(report, truth, object, recorder, wall_s);
  demo::write_summary_json(out, report, truth, object, recorder, wall_s);
  std::printf("report folder: %s\n", out.c_str());
  if (writer) std::printf("recorded run: %s (replay_info %s)\n", record.c_str(), record.c_str());
  return report.success ? program::success : program::run_failed;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("grip_demo", [&] { return run(argc, argv); });
}
