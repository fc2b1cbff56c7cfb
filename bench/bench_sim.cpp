// The simulated robot's cost per frame: a full run must be quick (issue #8: >= 100 stereo frames
// per second at 640x480 on one core). Peer: the naive way, the room ray cast over the whole
// image with the object tested at every pixel (no projected bounding box).
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <map>
#include <memory>

#include "activesense/sim/devices.hpp"

namespace as = activesense;
using as::geometry::Side;

namespace {

// The head fixated on the object at the zoom of the given motor position, as in a run.
as::sim::World& fixated_world(double zoom) {
  static std::map<double, std::unique_ptr<as::sim::World>> worlds;
  auto& world = worlds[zoom];
  if (!world) {
    world = std::make_unique<as::sim::World>(as::sim::WorldParameters{});
    world->command_head(world->head_model().fixate(world->truth().object_in_head).joints, {});
    world->command_lens(Side::left, zoom);
    world->command_lens(Side::right, zoom);
    for (int i = 0; i < 100; ++i) world->step();
  }
  return *world;
}

// The left camera of a world whose base has not turned (yaw 0), as the renderer sees it.
as::sim::WorldCamera left_camera(const as::sim::World& world) {
  as::sim::WorldCamera camera;
  const auto t = world.truth();
  camera.intrinsics = t.cameras[0].intrinsics;
  camera.distortion_k1 = t.distortion_k1[0];
  Eigen::Isometry3d world_from_head = Eigen::Isometry3d::Identity();
  world_from_head.translation() = Eigen::Vector3d(t.robot.x_m, t.robot.y_m, 0.0) + world.parameters().robot.head_in_base_m;
  camera.world_from_camera = world_from_head * t.cameras[0].head_from_camera;
  return camera;
}

}  // namespace

// One stereo frame: the world's step, both images rendered with blur and noise.
void BM_Sim_RenderStereo(benchmark::State& state) {
  auto& world = fixated_world(double(state.range(0)));
  for (auto _ : state) {
    world.step();
    benchmark::DoNotOptimize(world.image(Side::left).data);
    benchmark::DoNotOptimize(world.image(Side::right).data);
  }
  state.counters["stereo_fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sim_RenderStereo)->Arg(0)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same on one thread (the renderer's bands of rows not in parallel): its peer, the cost a
// study pays per frame when its runs already fill the cores.
void BM_Sim_RenderStereoOneThread(benchmark::State& state) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  BM_Sim_RenderStereo(state);
  cv::setNumThreads(threads);
}
BENCHMARK(BM_Sim_RenderStereoOneThread)->Arg(0)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

// One stereo frame while the base turns at 0.3 rad/s, the head still (zoom as range(0)):
// the exposure's motion blur on (range(1): exposure in ms) or off, side by side.
void BM_Sim_RenderStereoTurning(benchmark::State& state) {
  as::sim::WorldParameters parameters;
  parameters.render.exposure_s = 1e-3 * double(state.range(1));
  as::sim::World world(parameters);
  world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
  world.command_lens(Side::left, double(state.range(0)));
  world.command_lens(Side::right, double(state.range(0)));
  for (int i = 0; i < 100; ++i) world.step();
  world.command_base_velocity({0.0, 0.0, 0.3});
  for (int i = 0; i < 10; ++i) world.step();  // up to speed
  for (auto _ : state) {
    world.step();
    benchmark::DoNotOptimize(world.image(Side::left).data);
    benchmark::DoNotOptimize(world.image(Side::right).data);
  }
  state.counters["stereo_fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sim_RenderStereoTurning)
    ->Args({0, 0})->Args({0, 10})->Args({500, 0})->Args({500, 10})->Args({1000, 0})->Args({1000, 10})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The scene's shading of one image alone (no blur, no noise).
void BM_Sim_SceneRender(benchmark::State& state) {
  auto& world = fixated_world(500.0);
  const as::sim::WorldCamera camera = left_camera(world);
  cv::Mat image;
  for (auto _ : state) {
    world.scene().render(camera, 1.0, image);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_Sim_SceneRender)->Unit(benchmark::kMillisecond)->UseRealTime();

// Peer: every pixel traced with Scene::trace (the object tested everywhere, double precision
// per ray, no incremental ray directions).
void BM_Peer_NaiveTraceEveryPixel(benchmark::State& state) {
  auto& world = fixated_world(500.0);
  const as::sim::WorldCamera camera = left_camera(world);
  double sum = 0.0;
  for (auto _ : state) {
    for (int v = 0; v < camera.intrinsics.height; ++v) {
      for (int u = 0; u < camera.intrinsics.width; ++u) sum += world.scene().trace(camera, u, v).distance;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_Peer_NaiveTraceEveryPixel)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
