#pragma once
// A short stereo tracking run on the simulated robot, reduced to the task's data path: both
// cameras tracked, fused in the EKF, the head steered at the estimate. Record-and-replay tests
// (run folders, bags) run it live and on the replay and compare the estimates bit for bit.

#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/triangulation.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/vision/hierarchical_tracker.hpp"

namespace activesense::test {

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

struct Estimate {
  Eigen::Matrix<double, 9, 1> state;
  Eigen::Vector2d left, right;
  bool operator==(const Estimate& o) const { return state == o.state && left == o.left && right == o.right; }
};

// Tracks the object in both cameras and fuses them in the EKF, steering the head at the
// estimate: what the task does every frame, reduced to its data path.
// `on_frame` sees every frame grabbed (the first one initialises the trackers).
inline std::vector<Estimate> track(as::hw::StereoRig& rig, as::hw::Head& head, const cv::Rect2d& left_region,
                                   const cv::Rect2d& right_region, int frames,
                                   const std::function<void(const as::hw::StereoFrame&)>& on_frame = {}) {
  as::hw::StereoFrame frame;
  REQUIRE(rig.grab(frame, 100ms) == DeviceStatus::ok);
  if (on_frame) on_frame(frame);
  as::vision::HierarchicalTracker left, right;
  REQUIRE(left.initialise(frame.left, left_region));
  REQUIRE(right.initialise(frame.right, right_region));
  const auto& geometry = head.geometry();
  const auto cameras0 = frame.cameras(geometry);
  const auto centre = [](const cv::Rect2d& r) { return Eigen::Vector2d(r.x + 0.5 * r.width - 0.5, r.y + 0.5 * r.height - 0.5); };
  const auto t0 = as::geometry::triangulate(cameras0, centre(left_region), centre(right_region), 1.0, 1.0);
  REQUIRE(t0.ok());
  Eigen::Matrix<double, 9, 1> x0 = Eigen::Matrix<double, 9, 1>::Zero();
  x0.head<3>() = t0.point;
  Eigen::Matrix<double, 9, 9> p0 = Eigen::Matrix<double, 9, 9>::Identity() * 0.1;
  p0.topLeftCorner<3, 3>() = t0.covariance;
  as::estimation::TargetFilter<double> filter(x0, p0);
  const as::estimation::ConstantAccelerationModel<double> model{0.05};
  std::vector<Estimate> out;
  as::core::Stamp last = frame.stamp;
  for (int i = 0; i < frames; ++i) {
    REQUIRE(rig.grab(frame, 100ms) == DeviceStatus::ok);
    if (on_frame) on_frame(frame);
    model.predict(filter, as::core::seconds_between(last, frame.stamp));
    last = frame.stamp;
    const auto l = left.track(frame.left), r = right.track(frame.right);
    REQUIRE(l.status == as::vision::TrackStatus::tracking);
    REQUIRE(r.status == as::vision::TrackStatus::tracking);
    Eigen::Vector4d z;
    z << l.position, r.position;
    as::estimation::update_stereo(filter, frame.cameras(geometry), z, as::estimation::stereo_noise(0.5, 0.5));
    const auto fixation = geometry.fixate(Eigen::Vector3d(filter.state().head<3>()));
    if (fixation.ok()) head.command(fixation.joints, {}, 10ms);
    out.push_back({filter.state(), l.position, r.position});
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
    const auto t = world.truth();
    const auto k = world.lens_model().intrinsics(500.0);
    const auto cameras = world.head_model().cameras(t.joints, k, k);
    const auto region = [&](const as::geometry::CameraView<double>& view) {
      const auto p = as::geometry::project(view, t.object_in_head);
      return cv::Rect2d(p.pixel.x() - 15.5, p.pixel.y() - 15.5, 32, 32);
    };
    left_region = region(cameras.left);
    right_region = region(cameras.right);
  }
};

}  // namespace activesense::test
