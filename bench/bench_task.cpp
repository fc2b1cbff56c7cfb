// The task's cost per frame without the world's rendering (issue #21: at most 1 ms): the
// active-vision step on a recorded stereo sequence of the simulated robot approaching the
// object (both trackers, the filter's predict and update with the base's ego-motion, the
// template sizing, the gaze and the zoom planner's eq. (5) over the lenses' reach), the frames
// rendered once before timing.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/task/active_vision.hpp"

namespace as = activesense;
using namespace std::chrono_literals;

namespace {

// 100 stereo frames (4 s at 25 Hz) of the robot driving toward the object, the head fixating it
// at a 3.2x zoom, with each frame's odometry.
struct Recording {
  as::sim::SimRobot robot{as::sim::WorldParameters{}};
  std::vector<as::hw::StereoFrame> frames;
  std::vector<as::hw::Pose2> odometry;
  std::optional<cv::Rect2d> region;

  Recording() {
    as::sim::OperatorParameters o;
    o.focal_px = 1500.0;
    const auto selector = as::sim::operator_selection(robot, o);
    auto& world = robot.world();
    // The first frame is the operator's: the region is selected on it.
    as::hw::StereoFrame frame;
    robot.rig().grab(frame, 100ms);
    region = selector(frame);
    frames.push_back(frame);
    odometry.push_back(world.odometry().pose);
    world.command_base_velocity({0.2, 0.0, 0.0});
    for (int i = 1; i < 100; ++i) {
      world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
      robot.rig().grab(frame, 100ms);
      frames.push_back(frame);
      odometry.push_back(world.odometry().pose);
    }
  }
};

Recording& recording() {
  static Recording r;
  return r;
}

}  // namespace

// One frame of the task: track (both templates, the filter, the templates' size) and the gaze
// and zoom command (the planner), the tracker re-selected at the sequence's start.
void BM_Task_Step(benchmark::State& state) {
  auto& r = recording();
  if (!r.region) {
    state.SkipWithError("the operator selected nothing");
    return;
  }
  auto& robot = r.robot;
  as::task::ActiveVision vision(robot.head().geometry(), robot.left_lens().calibration(),
                                robot.right_lens().calibration(), robot.world().parameters().robot.head_in_base_m, {},
                                as::task::LensSpeeds{robot.left_lens().max_speed(), robot.right_lens().max_speed()});
  std::size_t i = 0;
  double stereo = 0.0;  // frames both cameras' trackers followed the target in (the step's full cost)
  for (auto _ : state) {
    if (i % r.frames.size() == 0) {
      state.PauseTiming();
      if (!vision.select(r.frames.front(), *r.region, r.odometry.front())) {
        state.SkipWithError("the selected region has no match in the right image");
        return;
      }
      state.ResumeTiming();
      i = 1;
    }
    const auto observation = vision.track(r.frames[i], r.odometry[i]);
    stereo += observation && observation->status == as::task::TargetStatus::stereo;
    benchmark::DoNotOptimize(vision.command(r.frames[i], std::nullopt));
    ++i;
  }
  state.counters["stereo_share"] = stereo / double(state.iterations());
}
BENCHMARK(BM_Task_Step)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
