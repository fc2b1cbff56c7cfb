// The active-vision step on the simulated robot: selection, template sizing, the zoom policy
// (fixed, classifier, planned with its texture cap), the lens deadband, the gaze command, and
// refused odometry.
#include <tuple>

#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/task/active_vision.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

struct Selected {
  as::sim::SimRobot robot{as::sim::WorldParameters{}};
  as::hw::StereoFrame frame;
  std::optional<as::task::ActiveVision> vision;

  explicit Selected(as::task::ActiveVisionParameters parameters = {}) {
    as::sim::OperatorParameters o;
    o.focal_px = 1200.0;
    o.zoom_settle_frames = 60;
    const auto selector = as::sim::operator_selection(robot, o);
    REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
    vision.emplace(robot.head().geometry(), robot.left_lens().calibration(), robot.right_lens().calibration(),
                   robot.world().parameters().robot.head_in_base_m, parameters,
                   as::task::LensSpeeds{robot.left_lens().max_speed(), robot.right_lens().max_speed()});
    const auto region = selector(frame);
    REQUIRE(region);
    REQUIRE(vision->select(frame, *region, robot.world().odometry().pose));
  }

  // Tracks the next frame (the frame period is then known).
  void next() {
    REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
    REQUIRE(vision->track(frame, robot.world().odometry().pose));
  }
};

}  // namespace

TEST_CASE("active vision: the selected region is matched in the right image and the estimate starts on the object") {
  Selected s;
  REQUIRE(s.vision->tracker().initialised());
  // The tracked point is on the object's surface, up to its semi-axes from the centre.
  CHECK((s.vision->target() - s.robot.world().truth().object_in_head).norm() < 0.06);
  // The templates cover template_footprint_m at 1200 px and the target's distance.
  const double expected = s.vision->parameters().template_footprint_m * 1200.0 / s.vision->target().norm();
  CHECK(s.vision->tracker().parameters().template_px ==
        std::clamp(int(std::lround(expected)), 16, s.vision->parameters().tracking.template_px));
  // The operator's square covers what the task's templates cover.
  CHECK(as::sim::OperatorParameters{}.template_footprint_m == as::task::ActiveVisionParameters{}.template_footprint_m);
}

TEST_CASE("active vision: a region without a right match is not selected") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  as::hw::StereoFrame frame;
  REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
  as::task::ActiveVision vision(robot.head().geometry(), robot.left_lens().calibration(),
                                robot.right_lens().calibration(), Eigen::Vector3d(0.1, 0.0, 0.8));
  frame.right = cv::Mat(frame.right.size(), frame.right.type(), cv::Scalar(100));  // nothing to match
  CHECK_FALSE(vision.select(frame, cv::Rect2d(300, 220, 32, 32), {}));
  CHECK_FALSE(vision.tracker().initialised());
  CHECK_FALSE(vision.command(frame, std::nullopt).head);
}

TEST_CASE("active vision: without zoom planning the lenses go to the fixed focal length, the left one to the classifier's") {
  as::task::ActiveVisionParameters p;
  p.zoom_planning = false;
  p.fixed_focal_px = 700.0;
  Selected s(p);
  const auto& lens = s.robot.left_lens().calibration();
  const auto& right_lens = s.robot.right_lens().calibration();  // each lens has its own table
  auto c = s.vision->command(s.frame, std::nullopt);
  REQUIRE(c.left_position);
  REQUIRE(c.right_position);
  CHECK(*c.left_position == Approx(lens.focal_to_position(700.0)));
  CHECK(*c.right_position == Approx(right_lens.focal_to_position(700.0)));
  c = s.vision->command(s.frame, as::task::ClassifierZoom{1500.0});
  REQUIRE(c.left_position);
  CHECK(*c.left_position == Approx(lens.focal_to_position(1500.0)));
  CHECK(*c.right_position == Approx(right_lens.focal_to_position(700.0)));
  // At the goal (within the deadband) nothing is sent.
  as::hw::StereoFrame there = s.frame;
  there.left_lens.position = lens.focal_to_position(700.0) + 0.4;
  there.right_lens.position = right_lens.focal_to_position(700.0) - 0.4;
  c = s.vision->command(there, std::nullopt);
  CHECK_FALSE(c.left_position);
  CHECK_FALSE(c.right_position);
}

TEST_CASE("active vision: the fixed-footprint rule zooms so that a template covers the footprint at the target's distance") {
  as::task::ActiveVisionParameters p;
  p.zoom_planning = false;
  p.footprint_zoom = true;
  p.fixed_focal_px = 700.0;  // not used by the rule
  Selected s(p);
  const double focal = p.tracking.template_px * s.vision->target().norm() / p.template_footprint_m;
  REQUIRE(focal > 1000.0);
  const auto c = s.vision->command(s.frame, std::nullopt);
  REQUIRE(c.left_position);
  REQUIRE(c.right_position);
  CHECK(*c.left_position == Approx(s.robot.left_lens().calibration().focal_to_position(focal)));
  CHECK(*c.right_position == Approx(s.robot.right_lens().calibration().focal_to_position(focal)));
  // While classifying the left lens goes to the classifier's focal length.
  const auto classifying = s.vision->command(s.frame, as::task::ClassifierZoom{1500.0});
  REQUIRE(classifying.left_position);
  CHECK(*classifying.left_position == Approx(s.robot.left_lens().calibration().focal_to_position(1500.0)));
}

TEST_CASE("active vision: without fitted templates they keep tracking.template_px") {
  as::task::ActiveVisionParameters p;
  p.fit_templates = false;
  Selected s(p);
  CHECK(s.vision->tracker().parameters().template_px == p.tracking.template_px);
  s.next();
  CHECK(s.vision->tracker().parameters().template_px == p.tracking.template_px);
}

TEST_CASE("active vision: before the frame period is known the lenses stay and the gaze fixates") {
  Selected s;
  const auto c = s.vision->command(s.frame, std::nullopt);
  CHECK_FALSE(s.vision->frame_period());
  CHECK_FALSE(c.left_position);
  CHECK_FALSE(c.right_position);
  CHECK_FALSE(c.zoom_bound);
  // The head goal puts the estimate on both optical axes.
  REQUIRE(c.head);
  const auto& k = s.frame.left_lens.intrinsics;
  const auto cameras = s.robot.head().geometry().cameras(*c.head, k, k);
  CHECK((as::geometry::project(cameras.left, s.vision->target()).pixel - Eigen::Vector2d(k.cx, k.cy)).norm() < 0.5);
}

TEST_CASE("active vision: planned zoom stays within the lens speed times the measured period and under the texture limit") {
  Selected s;
  s.next();
  REQUIRE(s.vision->frame_period());
  const double period_s = std::chrono::duration<double>(*s.vision->frame_period()).count();
  CHECK(period_s == Approx(s.robot.world().parameters().render.frame_period_s));
  // The limit in each lens's own table (the two lenses' calibrations differ).
  const double limit_px = s.vision->parameters().tracking.template_px * s.vision->target().norm() /
                          s.vision->parameters().template_footprint_m;
  const double cap_left = s.robot.left_lens().calibration().focal_to_position(limit_px);
  const double cap_right = s.robot.right_lens().calibration().focal_to_position(limit_px);
  const double step = s.robot.left_lens().max_speed() * period_s;
  const auto c = s.vision->command(s.frame, std::nullopt);
  REQUIRE(c.zoom_bound);
  for (const auto& [goal, now, cap] : {std::tuple{c.left_position, s.frame.left_lens.position, cap_left},
                                       std::tuple{c.right_position, s.frame.right_lens.position, cap_right}}) {
    const double g = goal.value_or(now);
    CHECK(g <= cap + 1e-9);
    CHECK((std::abs(g - now) <= step + 1e-9 || g == Approx(cap)));  // within reach, or sent down to the limit
  }
  // Both lenses above the limit: sent straight to it (they come down at full speed), the limit
  // binding.
  as::hw::StereoFrame above = s.frame;
  above.left_lens.position = cap_left + 40.0;
  above.right_lens.position = cap_right + 40.0;
  const auto down = s.vision->command(above, std::nullopt);
  REQUIRE(down.left_position);
  REQUIRE(down.right_position);
  CHECK(*down.left_position == Approx(cap_left));
  CHECK(*down.right_position == Approx(cap_right));
  CHECK(down.zoom_bound == as::zoom::ZoomBound::texture);
  // Without the limit (the paper's criterion alone) the planner may stay or zoom in.
  as::task::ActiveVisionParameters paper;
  paper.texture_limit = false;
  Selected u(paper);
  u.next();
  const auto free = u.vision->command(u.frame, std::nullopt);
  REQUIRE(free.zoom_bound);
  CHECK(*free.zoom_bound != as::zoom::ZoomBound::texture);
}

TEST_CASE("active vision: while classifying the planner takes the left lens to the classifier's focal length") {
  Selected s;
  s.next();
  const auto& lens = s.robot.left_lens().calibration();
  const double step = s.robot.left_lens().max_speed() * std::chrono::duration<double>(*s.vision->frame_period()).count();
  // Out of reach (from about 1200 px to 600): sent there (it moves at full speed), w_c deciding.
  REQUIRE(std::abs(s.frame.left_lens.position - lens.focal_to_position(600.0)) > step);
  const auto far = s.vision->command(s.frame, as::task::ClassifierZoom{600.0, 0.01});
  REQUIRE(far.left_position);
  CHECK(*far.left_position == Approx(lens.focal_to_position(600.0)));
  CHECK(far.zoom_bound == as::zoom::ZoomBound::classifier);
  // In reach: within the tolerance of it.
  as::hw::StereoFrame near = s.frame;
  near.left_lens.position = lens.focal_to_position(600.0) + 5.0;
  const auto c = s.vision->command(near, as::task::ClassifierZoom{600.0, 0.01});
  const double goal = c.left_position.value_or(near.left_lens.position);
  CHECK(std::abs(lens.intrinsics(goal).fx - 600.0) <= 0.01 * 600.0 + 1e-9);
}

TEST_CASE("active vision: non-finite odometry is refused and changes nothing") {
  Selected s;
  const Eigen::Vector3d before = s.vision->target();
  CHECK_FALSE(s.vision->track(s.frame, {std::nan(""), 0.0, 0.0}));
  CHECK(s.vision->target() == before);
  // Finite odometry tracks the next frame.
  as::hw::StereoFrame next;
  REQUIRE(s.robot.rig().grab(next, 100ms) == DeviceStatus::ok);
  const auto o = s.vision->track(next, s.robot.world().odometry().pose);
  REQUIRE(o);
  CHECK(o->status == as::task::TargetStatus::stereo);
}

TEST_CASE("active vision: bad parameters are refused") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  const auto make = [&](as::task::ActiveVisionParameters p) {
    return as::task::ActiveVision(robot.head().geometry(), robot.left_lens().calibration(),
                                  robot.right_lens().calibration(), Eigen::Vector3d(0.1, 0.0, 0.8), p);
  };
  as::task::ActiveVisionParameters p;
  p.min_template_px = 100;
  CHECK_THROWS_AS(make(p), as::core::InvalidArgument);
  p = {};
  p.template_footprint_m = 0.0;
  CHECK_THROWS_AS(make(p), as::core::InvalidArgument);
  p = {};
  p.lens_deadband = -1.0;
  CHECK_THROWS_AS(make(p), as::core::InvalidArgument);
}
