// The simulated world's time (issue #19, item 4): the task computer's processing time delays
// every command and drops the frames that arrive meanwhile; the exposure blurs the image along
// the head's and base's motion. Lock-step (processing 0, exposure 0) is the ideal.
#include <catch2/catch.hpp>

#include <limits>

#include <opencv2/imgproc.hpp>

#include "activesense/sim/devices.hpp"
#include "still_world.hpp"

namespace as = activesense;
using as::geometry::Side;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

as::sim::WorldParameters still_world(double processing_s, double exposure_s) {
  as::sim::WorldParameters p = as::sim::testing::still_world();
  p.robot.processing_s = processing_s;
  p.render.exposure_s = exposure_s;
  return p;
}

// The first frame index (0, 1, ...) at which `moved` holds, stepping the world; -1 if none in 40.
template <typename Moved>
int first_frame(as::sim::World& world, Moved moved) {
  for (int i = 0; i < 40; ++i) {
    if (moved()) return int(world.frame());
    world.step();
  }
  return -1;
}

// The mean squared horizontal and vertical gradients of an image's centre.
std::pair<double, double> gradient_energy(const cv::Mat& image) {
  cv::Mat centre = image(cv::Rect(image.cols / 4, image.rows / 4, image.cols / 2, image.rows / 2)), gx, gy;
  cv::Sobel(centre, gx, CV_32F, 1, 0);
  cv::Sobel(centre, gy, CV_32F, 0, 1);
  return {cv::mean(gx.mul(gx))[0], cv::mean(gy.mul(gy))[0]};
}

}  // namespace

TEST_CASE("sim timing: the camera hands the task every frames_per_estimate-th frame") {
  for (const auto& [processing_s, frames] : {std::pair{0.0, 1}, {0.02, 1}, {0.04, 1}, {0.1, 3}, {0.16, 4}, {0.199, 5}}) {
    CAPTURE(processing_s);
    as::sim::SimRobot robot(still_world(processing_s, 0.0));
    CHECK(robot.world().frames_per_estimate() == frames);
    as::hw::StereoFrame a, b;
    REQUIRE(robot.rig().grab(a, 100ms) == DeviceStatus::ok);
    REQUIRE(robot.rig().grab(b, 100ms) == DeviceStatus::ok);
    CHECK((b.stamp - a.stamp) == std::chrono::milliseconds(40 * frames));
    CHECK(b.sequence == a.sequence + std::uint64_t(frames));
    CHECK(a.left_lens.stamp == a.stamp);  // both images and the readings of one instant
  }
  // The paper's rate: 6.25 position estimates per second at 25 Hz.
  as::sim::SimRobot paper(still_world(0.16, 0.0));
  as::hw::StereoFrame frame;
  for (int i = 0; i < 26; ++i) REQUIRE(paper.rig().grab(frame, 100ms) == DeviceStatus::ok);
  CHECK(frame.stamp.seconds() == Approx(4.0));
}

TEST_CASE("sim timing: every command acts the processing time later than in lock-step") {
  for (const double processing_s : {0.0, 0.04, 0.12}) {
    CAPTURE(processing_s);
    const int late = int(std::lround(processing_s / 0.04));  // frames
    const auto p = still_world(processing_s, 0.0);
    {
      as::sim::World world(p);
      world.command_head({0.0, as::core::deg_to_rad(-10.0), 0.0}, {});
      // The head's own latency (40 ms) comes on top: it first moves between frames 1 + late and 2 + late.
      CHECK(first_frame(world, [&] { return world.truth().joints.vergence_left_rad < 0.0; }) == 2 + late);
    }
    {
      as::sim::World world(p);
      world.command_lens(Side::left, 500.0);
      CHECK(first_frame(world, [&] { return world.lens_position(Side::left) > 0.0; }) == 3 + late);
    }
    {
      as::sim::World world(p);
      world.command_base_velocity({0.2, 0.0, 0.0});
      CHECK(first_frame(world, [&] { return world.truth().robot.x_m > p.robot_start.x_m; }) == 1 + late);
      // A stop is the motors' brake: at once, and the commands on their way are dropped.
      world.command_base_velocity({0.2, 0.0, 0.0});
      world.stop_base();
      const double x = world.truth().robot.x_m;
      for (int i = 0; i < 10; ++i) world.step();
      CHECK(world.truth().robot.x_m == x);
    }
    {
      as::sim::World world(p);
      world.command_gripper(as::sim::World::GripperAction::close);
      const int done = first_frame(world, [&] { return !world.gripper_state().busy; });
      CHECK(done == int(std::lround(p.robot.gripper_motion_s / 0.04)) + late);
    }
  }
}

TEST_CASE("sim timing: the exposure blurs the image along the head's motion, a still head stays sharp") {
  // The left camera turns inward (vergence) at the head's full speed: the image moves sideways,
  // about 31 px per frame at 500 px. The image of frame `frame` with the exposure set.
  const auto turning = [](double exposure_s, int frame) {
    as::sim::World world(still_world(0.0, exposure_s));
    world.command_head({0.0, as::core::deg_to_rad(-30.0), 0.0}, {});
    for (int i = 0; i < frame; ++i) world.step();
    REQUIRE(world.truth().joints.vergence_left_rad < as::core::deg_to_rad(-3.0));
    return world.image(Side::left).clone();
  };
  // 30 ms of the 40 ms period: the camera at the exposure's start is 3/4 of the way back.
  const double exposure_s = 0.03, back = exposure_s / 0.04;
  const cv::Mat before = turning(0.0, 4), sharp = turning(0.0, 5), blurred = turning(exposure_s, 5);
  const auto [sharp_x, sharp_y] = gradient_energy(sharp);
  const auto [blurred_x, blurred_y] = gradient_energy(blurred);
  // 90 deg/s over 30 ms at 500 px is about 24 px: the horizontal detail goes, much more of the
  // vertical stays (a sideways smear also lowers the vertical gradients of small texture).
  CAPTURE(sharp_x, sharp_y, blurred_x, blurred_y);
  CHECK(blurred_x < 0.3 * sharp_x);
  CHECK(blurred_x / sharp_x < 0.5 * (blurred_y / sharp_y));
  // The image integrates the exposure: b(x) shows what a shows at x + dx, for the best dx. From
  // frame 4 to 5 the scene moves by `full`; the blurred image's content lies half the exposure's
  // motion (back x full) back toward where it was, with full's sign.
  const auto best_shift = [&](const cv::Mat& a, const cv::Mat& b) {
    double best = 1e300;
    int at = 0;
    for (int dx = -45; dx <= 45; ++dx) {
      const cv::Rect ra(120 + dx, 100, 400, 280), rb(120, 100, 400, 280);
      const double d = cv::norm(a(ra), b(rb), cv::NORM_L1);
      if (d < best) best = d, at = dx;
    }
    return at;
  };
  const int full = best_shift(sharp, before), shift = best_shift(sharp, blurred);
  CAPTURE(full, shift);
  CHECK(std::abs(full) >= 25);
  CHECK(std::abs(full) <= 40);
  CHECK(shift * full > 0);
  CHECK(std::abs(shift - 0.5 * back * full) <= 2.0);

  // A still head and base: the exposure changes nothing, pixel for pixel.
  const auto still = [](double exposure_s) {
    as::sim::World world(still_world(0.0, exposure_s));
    for (int i = 0; i < 5; ++i) world.step();
    return world.image(Side::left).clone();
  };
  CHECK(cv::norm(still(0.0), still(0.02), cv::NORM_INF) == 0.0);
}

TEST_CASE("sim timing: bad times are refused with the parameter's name") {
  auto p = still_world(0.0, 0.0);
  p.render.exposure_s = 0.05;  // longer than the frame period
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("exposure_s"));
  p.render.exposure_s = -0.001;
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("exposure_s"));
  p = still_world(-0.01, 0.0);
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("processing_s"));
  p = still_world(std::numeric_limits<double>::quiet_NaN(), 0.0);
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("processing_s"));
  p = still_world(20.0, 0.0);
  CHECK_THROWS_WITH(as::sim::World(p), Catch::Contains("processing_s"));
}
