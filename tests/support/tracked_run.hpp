#pragma once
// A short stereo tracking run on the simulated robot through the task's own parts: the
// StereoTargetTracker (both cameras tracked, fused in the EKF) and the GazeController steering
// the head at the estimate. Record-and-replay tests (run folders, bags) run it live and on the
// replay and compare the estimates bit for bit.

#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "activesense/geometry/projection.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/stereo_target_tracker.hpp"

namespace activesense::test {

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

struct Estimate {
  Eigen::Matrix<double, 9, 1> state;
  Eigen::Vector2d left, right;
  bool operator==(const Estimate& o) const { return state == o.state && left == o.left && right == o.right; }
};

// Tracks the object with the task's StereoTargetTracker from the regions in the first frame,
// steering the head at the estimate with the task's GazeController, for `frames` more frames.
// `on_frame` sees every frame grabbed (the first one initialises the tracker).
inline std::vector<Estimate> track(as::hw::StereoRig& rig, as::hw::Head& head, const cv::Rect2d& left_region,
                                   const cv::Rect2d& right_region, int frames,
                                   const std::function<void(const as::hw::StereoFrame&)>& on_frame = {}) {
  as::hw::StereoFrame frame;
  REQUIRE(rig.grab(frame, 100ms) == DeviceStatus::ok);
  if (on_frame) on_frame(frame);
  const auto& geometry = head.geometry();
  as::task::StereoTargetTracker tracker;
  REQUIRE(tracker.initialise(frame, geometry, left_region, right_region));
  const as::task::GazeController gaze(geometry);
  std::vector<Estimate> out;
  for (int i = 0; i < frames; ++i) {
    REQUIRE(rig.grab(frame, 100ms) == DeviceStatus::ok);
    if (on_frame) on_frame(frame);
    const auto observation = tracker.update(frame, geometry);
    REQUIRE(observation.status == as::task::TargetStatus::stereo);
    const Eigen::Vector3d target = tracker.filter().state().head<3>();
    if (const auto goal = gaze.goal(target)) head.command(*goal, {}, 10ms);
    out.push_back({tracker.filter().state(), observation.tracks[0].position, observation.tracks[1].position});
  }
  return out;
}

// A sim robot whose head and left/right lenses are brought to the object first, and the
// object's regions in both images at that moment.
struct Scenario {
  as::sim::SimRobot robot{as::sim::WorldParameters{}};
  cv::Rect2d left_region, right_region;
  Scenario() {
    auto& world = robot.world();
    robot.head().command(world.head_model().fixate(world.truth().object_in_head).joints, {}, 10ms);
    robot.left_lens().command_position(500.0, 10ms);
    robot.right_lens().command_position(500.0, 10ms);
    as::hw::Frame frame;
    for (int i = 0; i < 60; ++i) robot.left_camera().grab(frame, 10ms);
    // The regions the next frame will show the object in (the world holds still meanwhile).
    // The true cameras (the head and lenses differ from the nominal models by their calibration
    // error); the distortion is negligible this near the image centre.
    const auto t = world.truth();
    const auto region = [&](const as::geometry::CameraView<double>& view) {
      const auto p = as::geometry::project(view, t.object_in_head);
      return cv::Rect2d(p.pixel.x() - 15.5, p.pixel.y() - 15.5, 32, 32);
    };
    left_region = region(t.cameras[0]);
    right_region = region(t.cameras[1]);
  }
};

}  // namespace activesense::test
