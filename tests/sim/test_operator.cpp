// The simulated operator works from the images: centres the object by what the image shows,
// zooms by the width it sees, and clicks a square near the object's centre with the set click
// error (or exactly, as the ideal operator).
#include <catch2/catch.hpp>

#include "activesense/sim/operator.hpp"

namespace as = activesense;
using namespace std::chrono_literals;

namespace test_operator {

// The square covers this much of the object (of 0.09 m, as the operator knows it).
const double footprint_m = as::sim::OperatorParameters{}.template_footprint_m;

// Where the object's centre appears in the true left image, and how wide the object appears.
std::pair<Eigen::Vector2d, double> seen_in_left(const as::sim::World& world) {
  const auto t = world.truth();
  const as::sim::WorldCamera lens{Eigen::Isometry3d::Identity(), t.cameras[0].intrinsics, t.distortion_k1[0]};
  const Eigen::Vector3d p = t.cameras[0].head_from_camera.inverse() * t.object_in_head;
  return {lens.pixel(p), t.focal_px[0] * 2.0 * world.parameters().object.semi_axis_y_m / p.norm()};
}

// The operator's selection on the next frame (the operator has pointed the head and lenses).
cv::Rect2d select_once(as::sim::SimRobot& robot, const as::sim::OperatorParameters& o) {
  const auto selector = as::sim::operator_selection(robot, o);
  as::hw::StereoFrame frame;
  REQUIRE(robot.rig().grab(frame, 100ms) == as::hw::DeviceStatus::ok);
  const auto region = selector(frame);
  REQUIRE(region);
  return *region;
}

}  // namespace test_operator

using test_operator::footprint_m;
using test_operator::seen_in_left;
using test_operator::select_once;

TEST_CASE("operator: centres the object by the image, zooms by the width seen, clicks near its centre") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  const cv::Rect2d region = select_once(robot, {});
  const auto [centre, width] = seen_in_left(robot.world());
  // The look-and-turn steps bring the object near the centre despite the calibration error.
  const auto k = robot.world().truth().cameras[0].intrinsics;
  CHECK(std::abs(centre.x() - k.cx) < 10.0);
  CHECK(std::abs(centre.y() - k.cy) < 10.0);
  // The zoom: 40 px wanted, read with a click's size error (sd 10 %).
  CHECK(width > 40.0 * 0.6);
  CHECK(width < 40.0 * 1.4);
  // The click: within 4 sd of the centre, the square footprint_m / 0.09 of the width seen, +-4 sd.
  const Eigen::Vector2d clicked(region.x + 0.5 * (region.width - 1.0), region.y + 0.5 * (region.height - 1.0));
  CHECK((clicked - centre).norm() < 4.0 * 2.0 * std::sqrt(2.0));
  CHECK(region.width == region.height);
  CHECK(region.width >= 16.0);
  CHECK(region.width <= 48.0);
  CHECK(std::abs(region.width - footprint_m / 0.09 * width) < 0.4 * footprint_m / 0.09 * width + 1.0);
}

TEST_CASE("operator: the ideal operator clicks the object's centre with the templates' size") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  as::sim::OperatorParameters o;
  o.click_position_sd_px = 0.0;
  o.click_size_sd = 0.0;
  const cv::Rect2d region = select_once(robot, o);
  const auto [centre, width] = seen_in_left(robot.world());
  CHECK(region.x + 0.5 * (region.width - 1.0) == Approx(centre.x()).margin(1e-9));
  CHECK(region.y + 0.5 * (region.height - 1.0) == Approx(centre.y()).margin(1e-9));
  CHECK(region.width == std::clamp(std::round(footprint_m / 0.09 * width), 16.0, 48.0));
}

TEST_CASE("operator: the click errors have the set spread over runs", "[slow]") {
  as::sim::OperatorParameters o;
  o.centring_steps = 0;
  o.settle_frames = o.zoom_settle_frames = 0;
  o.min_region_px = 1;
  o.max_region_px = 1000;
  std::vector<double> dx, size_ratio;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    as::sim::WorldParameters p;
    p.seed = seed;
    p.robot_start = {-1.2, 0.0, 0.0};  // the object in view at the wide lens, 1.1 m ahead
    as::sim::SimRobot robot(p);
    const cv::Rect2d region = select_once(robot, o);
    const auto [centre, width] = seen_in_left(robot.world());
    dx.push_back(region.x + 0.5 * (region.width - 1.0) - centre.x());
    size_ratio.push_back(region.width / (footprint_m / 0.09 * width));
  }
  const auto sd = [](const std::vector<double>& v) {
    double m = 0.0, s = 0.0;
    for (const double x : v) m += x / double(v.size());
    for (const double x : v) s += (x - m) * (x - m) / double(v.size() - 1);
    return std::sqrt(s);
  };
  // 60 draws: an sd within 30 % (3.3 of its standard errors); the size also rounds to whole pixels.
  CHECK(sd(dx) == Approx(2.0).epsilon(0.3));
  CHECK(sd(size_ratio) == Approx(0.10).epsilon(0.3));
}

TEST_CASE("operator: a fixed focal length and region size are kept and bad parameters are refused") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  as::sim::OperatorParameters o;
  o.focal_px = 900.0;
  o.min_region_px = o.max_region_px = 30;
  CHECK(select_once(robot, o).width == 30.0);
  CHECK(robot.world().truth().focal_px[0] == Approx(900.0).epsilon(0.03));
  o.min_region_px = 40;
  CHECK_THROWS_AS(as::sim::operator_selection(robot, o), as::core::InvalidArgument);
  o = {};
  o.focal_px = -1.0;
  CHECK_THROWS_AS(as::sim::operator_selection(robot, o), as::core::InvalidArgument);
  o = {};
  o.click_size_sd = -0.1;
  CHECK_THROWS_WITH(as::sim::operator_selection(robot, o), Catch::Contains("click_size_sd"));
}
