// The simulated operator: points the head at the object, zooms as asked, and marks the object's
// centre with a square of the templates' size.
#include <catch2/catch.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/sim/operator.hpp"

namespace as = activesense;
using namespace std::chrono_literals;

TEST_CASE("operator: zooms to the object's width, fixates it and marks its centre") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  const auto selector = as::sim::operator_selection(robot);
  const auto truth = robot.world().truth();
  const double distance = truth.object_in_head.norm();
  const double focal = std::clamp(40.0 * distance / 0.09, robot.world().lens_model().min_focal_px(),
                                  robot.world().lens_model().max_focal_px());
  CHECK(truth.focal_px[0] == Approx(focal).epsilon(0.01));
  CHECK(truth.focal_px[1] == Approx(focal).epsilon(0.01));
  as::hw::StereoFrame frame;
  REQUIRE(robot.rig().grab(frame, 100ms) == as::hw::DeviceStatus::ok);
  const auto region = selector(frame);
  REQUIRE(region);
  const double size = std::clamp(std::round(0.07 * focal / distance), 16.0, 48.0);
  CHECK(region->width == size);
  CHECK(region->height == size);
  // Centred near the image centre: the head fixates the object.
  const cv::Point2d centre(region->x + 0.5 * (size - 1.0), region->y + 0.5 * (size - 1.0));
  CHECK(std::abs(centre.x - frame.left_lens.intrinsics.cx) < 5.0);
  CHECK(std::abs(centre.y - frame.left_lens.intrinsics.cy) < 5.0);
}

TEST_CASE("operator: a fixed focal length and region size are kept and bad parameters are refused") {
  as::sim::SimRobot robot(as::sim::WorldParameters{});
  as::sim::OperatorParameters o;
  o.focal_px = 900.0;
  o.min_region_px = o.max_region_px = 30;
  const auto selector = as::sim::operator_selection(robot, o);
  CHECK(robot.world().truth().focal_px[0] == Approx(900.0).epsilon(0.01));
  as::hw::StereoFrame frame;
  REQUIRE(robot.rig().grab(frame, 100ms) == as::hw::DeviceStatus::ok);
  CHECK(selector(frame)->width == 30.0);
  o.min_region_px = 40;
  CHECK_THROWS_AS(as::sim::operator_selection(robot, o), as::core::InvalidArgument);
  o = {};
  o.focal_px = -1.0;
  CHECK_THROWS_AS(as::sim::operator_selection(robot, o), as::core::InvalidArgument);
}
