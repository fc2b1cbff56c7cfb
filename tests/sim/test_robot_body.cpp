// The robot's bodies (issue #19, item 9): the footprint test against brute force, the jaws'
// closing extent, the gripper in the images of the final approach, the stand stopping the base,
// and a fast contact knocking the object over.
#include <random>

#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "activesense/geometry/projection.hpp"
#include "activesense/sim/world.hpp"
#include "still_world.hpp"

namespace as = activesense;
using as::geometry::Side;

namespace {

// Whether some point of a fine grid over the box's rectangle lies inside the ellipse.
bool meets_by_sampling(const as::sim::BodyBox& box, const as::sim::Ellipse& e) {
  const double c = std::cos(e.yaw_rad), s = std::sin(e.yaw_rad);
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      const Eigen::Vector3d local((i / 100.0 - 1.0) * box.half_size_m.x(), (j / 100.0 - 1.0) * box.half_size_m.y(), 0.0);
      const Eigen::Vector2d p = (box.pose * local).head<2>() - e.centre;
      const double x = (c * p.x() + s * p.y()) / e.semi_x_m, y = (-s * p.x() + c * p.y()) / e.semi_y_m;
      if (x * x + y * y <= 1.0) return true;
    }
  }
  return false;
}

as::sim::BodyBox box_at(double x, double y, double yaw, double hx, double hy) {
  as::sim::BodyBox b;
  b.pose = Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  b.half_size_m = Eigen::Vector3d(hx, hy, 0.1);
  return b;
}

// A quiet world with the base facing the object, its axis `intrusion_m` inside the gripper's
// mouth, the head fixating the object.
as::sim::WorldParameters facing_object(double intrusion_m) {
  as::sim::WorldParameters p = as::sim::testing::still_world();
  p.robot_start = {-(p.robot.gripper_mouth_x_m - intrusion_m), 0.0, 0.0};
  p.object_pose = {0.0, 0.0, as::core::deg_to_rad(90.0)};
  return p;
}

void fixate_object(as::sim::World& world) {
  world.command_head(world.head_model().fixate(world.truth().object_in_head).joints, {});
  for (int i = 0; i < 60; ++i) world.step();
}

// Drives at `velocity` (base frame) for `frames` frames.
void drive(as::sim::World& world, const as::hw::BaseVelocity& velocity, int frames) {
  for (int i = 0; i < frames; ++i) {
    world.command_base_velocity(velocity);
    world.step();
  }
}

}  // namespace

TEST_CASE("sim bodies: a box's footprint meets an ellipse exactly where sampling finds an overlap") {
  // Touching configurations, exact: a 2 x 2 square against a circle of radius 0.5.
  const auto square = box_at(0.0, 0.0, 0.0, 1.0, 1.0);
  CHECK(as::sim::footprint_meets(square, {{1.49, 0.0}, 0.5, 0.5, 0.0}));
  CHECK_FALSE(as::sim::footprint_meets(square, {{1.51, 0.0}, 0.5, 0.5, 0.0}));
  CHECK(as::sim::footprint_meets(square, {{1.35, 1.35}, 0.5, 0.5, 0.0}));        // 0.495 from the corner
  CHECK_FALSE(as::sim::footprint_meets(square, {{1.36, 1.36}, 0.5, 0.5, 0.0}));  // 0.509
  CHECK(as::sim::footprint_meets(square, {{0.2, -0.3}, 0.1, 0.1, 0.0}));         // inside
  CHECK(as::sim::footprint_meets(box_at(0, 0, 0, 0.1, 0.1), {{0.0, 0.0}, 5.0, 5.0, 0.0}));  // the box inside
  // A long thin ellipse reaches the square only when turned toward it.
  CHECK(as::sim::footprint_meets(square, {{0.0, 1.9}, 1.0, 0.2, as::core::deg_to_rad(90.0)}));
  CHECK_FALSE(as::sim::footprint_meets(square, {{0.0, 1.3}, 1.0, 0.2, 0.0}));
  // Random boxes and ellipses against the grid: they agree but where the overlap is thinner than
  // the grid's spacing (a hundredth of the box).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> place(-0.6, 0.6), size(0.05, 0.4), angle(-3.2, 3.2);
  int meeting = 0, disagreeing = 0;
  for (int k = 0; k < 300; ++k) {
    const auto box = box_at(place(rng), place(rng), angle(rng), size(rng), size(rng));
    const as::sim::Ellipse e{{place(rng), place(rng)}, size(rng), size(rng), angle(rng)};
    const bool exact = as::sim::footprint_meets(box, e), sampled = meets_by_sampling(box, e);
    meeting += exact;
    if (exact != sampled) {
      ++disagreeing;
      // Only a meeting the grid missed, never the reverse.
      CHECK(exact);
      CHECK_FALSE(sampled);
    }
  }
  // Bad input is refused, not answered.
  CHECK_THROWS(as::sim::footprint_meets(box_at(0, 0, 0, 0.0, 1.0), {{0.0, 0.0}, 1.0, 1.0, 0.0}));
  CHECK_THROWS(as::sim::footprint_meets(square, {{0.0, 0.0}, 0.0, 1.0, 0.0}));
  CHECK_THROWS(as::sim::footprint_meets(square, {{std::nan(""), 0.0}, 1.0, 1.0, 0.0}));
  CHECK(meeting > 60);
  CHECK(meeting < 240);
  CHECK(disagreeing <= 6);
}

TEST_CASE("sim bodies: the jaws close on the object's extent across them") {
  const as::sim::Ellipse e{{0.0, 0.0}, 0.03, 0.045, 0.0};
  CHECK(as::sim::half_extent_along(e, 0.0) == Approx(0.03));
  CHECK(as::sim::half_extent_along(e, as::core::deg_to_rad(90.0)) == Approx(0.045));
  const as::sim::Ellipse turned{{1.0, 2.0}, 0.03, 0.045, as::core::deg_to_rad(30.0)};
  for (const double direction : {0.0, 0.4, 1.3, 2.9}) {
    // The largest projection of the boundary on the direction.
    double largest = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const double t = 2.0 * as::core::pi<double> * i / 20000.0;
      const Eigen::Vector2d local(0.03 * std::cos(t), 0.045 * std::sin(t));
      const Eigen::Vector2d p = Eigen::Rotation2Dd(turned.yaw_rad) * local;
      largest = std::max(largest, p.dot(Eigen::Vector2d(std::cos(direction), std::sin(direction))));
    }
    CHECK(as::sim::half_extent_along(turned, direction) == Approx(largest).epsilon(1e-6));
  }
  const auto boxes = as::sim::gripper_boxes({}, 0.35, 0.50, 0.05, 0.1);
  REQUIRE(boxes.size() == 3);  // palm, left jaw, right jaw
  CHECK(boxes[1].pose.translation().y() - boxes[1].half_size_m.y() == Approx(0.05));
  CHECK(boxes[2].pose.translation().y() + boxes[2].half_size_m.y() == Approx(-0.05));
  CHECK(boxes[1].pose.translation().x() + boxes[1].half_size_m.x() == Approx(0.50));
  CHECK(boxes[0].pose.translation().x() + boxes[0].half_size_m.x() == Approx(0.35));
  CHECK(boxes[0].pose.translation().z() == Approx(as::sim::BodyParameters{}.gripper_height_m + 0.1));
}

TEST_CASE("sim bodies: the gripper is seen in the final approach, and not when bodies are ideal") {
  auto p = facing_object(0.08);
  as::sim::World with(p);
  p.body = as::sim::BodyParameters::ideal();
  as::sim::World without(p);
  fixate_object(with);
  fixate_object(without);
  cv::Mat difference;
  cv::absdiff(with.image(Side::left), without.image(Side::left), difference);
  const int changed = cv::countNonZero(difference > 10);
  INFO("pixels the gripper changes: " << changed);
  CHECK(changed > 2000);  // the jaws beside the object and the palm below it
  // Where a jaw's centre projects, the ray hits the robot.
  const auto t = with.truth();
  const auto jaw = with.gripper_bodies()[1];
  Eigen::Isometry3d world_from_head = Eigen::Isometry3d::Identity();
  world_from_head.translation() = Eigen::Vector3d(t.robot.x_m, t.robot.y_m, 0.0) + p.robot.head_in_base_m;
  const auto projection = as::geometry::project(t.cameras[0], world_from_head.inverse() * jaw.pose.translation());
  REQUIRE(projection.ok());
  as::sim::WorldCamera camera;
  camera.world_from_camera = world_from_head * t.cameras[0].head_from_camera;
  camera.intrinsics = t.cameras[0].intrinsics;
  const auto bodies = with.gripper_bodies();
  CHECK(with.scene().trace(camera, projection.pixel.x(), projection.pixel.y(), bodies).surface ==
        as::sim::Surface::robot);
  CHECK(with.scene().trace(camera, projection.pixel.x(), projection.pixel.y()).surface != as::sim::Surface::robot);
  // Closing on the object brings the jaws to it: they change the image again.
  const cv::Mat open = with.image(Side::left).clone();
  with.command_gripper(as::sim::World::GripperAction::close);
  for (int i = 0; i < 30; ++i) with.step();
  REQUIRE(with.truth().holding);
  cv::absdiff(with.image(Side::left), open, difference);
  CHECK(cv::countNonZero(difference > 10) > 200);
}

TEST_CASE("sim bodies: the renderer draws the gripper at exactly the pixels whose ray trace() finds on it") {
  // Two worlds alike but for the gripper's grey (black and light; no blur, noise or exposure
  // control, which would spread a change): the pixels that differ are the gripper's.
  auto p = facing_object(0.08);
  p.render.blur_sigma_px = 0.0;
  p.render.auto_exposure = as::sim::AutoExposure::fixed();
  p.body.albedo = 0.0;
  as::sim::World black(p);
  p.body.albedo = 200.0;
  as::sim::World light(p);
  fixate_object(black);
  fixate_object(light);
  const cv::Mat& a = black.image(Side::left);
  const cv::Mat& b = light.image(Side::left);
  const auto t = black.truth();
  as::sim::WorldCamera camera;
  Eigen::Isometry3d world_from_head = Eigen::Isometry3d::Identity();
  world_from_head.translation() = Eigen::Vector3d(t.robot.x_m, t.robot.y_m, 0.0) + p.robot.head_in_base_m;
  camera.world_from_camera = world_from_head * t.cameras[0].head_from_camera;
  camera.intrinsics = t.cameras[0].intrinsics;
  camera.distortion_k1 = t.distortion_k1[0];
  const auto bodies = black.gripper_bodies();
  int robot = 0, robot_unchanged = 0, changed_elsewhere = 0;
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      const bool on_robot = black.scene().trace(camera, u, v, bodies).surface == as::sim::Surface::robot;
      const bool changed = a.at<std::uint8_t>(v, u) != b.at<std::uint8_t>(v, u);
      robot += on_robot;
      robot_unchanged += on_robot && !changed;
      changed_elsewhere += !on_robot && changed;
    }
  }
  INFO("gripper pixels " << robot);
  CHECK(robot > 2000);
  CHECK(robot_unchanged == 0);
  CHECK(changed_elsewhere == 0);
}

TEST_CASE("sim bodies: the stand stops the base, and a fast contact knocks the object off it") {
  // The base is 44 cm wide; from 1 m to the stand's right it drives sideways into it (the
  // gripper, 32 to 50 cm ahead of the base's centre, passes the object by).
  auto sideways = facing_object(0.0);
  sideways.robot_start = {0.0, -1.0, 0.0};
  SECTION("slowly into the stand: stopped, the object stays") {
    auto p = sideways;
    p.body.knock_over_speed_m_s = 0.5;  // nothing this slow knocks it over
    as::sim::World world(p);
    drive(world, {0.0, 0.2, 0.0}, 200);  // 8 s at up to 20 cm/s: 1.6 m if nothing were in the way
    const auto t = world.truth();
    CHECK_FALSE(t.knocked_over);
    CHECK(t.blocked_steps > 100);
    // Stopped where the footprint meets the stand: the base's side short of the stand's edge
    // by less than the last step (8 mm at 20 cm/s).
    const double side = t.robot.y_m + p.body.base_half_width_m;
    CHECK(side < -p.object.stand_radius_m + 1e-9);
    CHECK(side > -p.object.stand_radius_m - 0.01);
    CHECK(t.object_world.z() == Approx(p.object.centre_height_m()));
    CHECK(world.odometry().pose.y_m == Approx(t.robot.y_m - p.robot_start.y_m).margin(1e-9));
    CHECK_FALSE(world.odometry().moving);
    // Backing away is free.
    drive(world, {0.0, -0.1, 0.0}, 20);
    CHECK(world.truth().robot.y_m < t.robot.y_m - 0.02);
  }
  SECTION("fast into the stand: the object falls off it and the truth says so") {
    as::sim::World world(sideways);
    drive(world, {0.0, 0.2, 0.0}, 200);
    const auto t = world.truth();
    CHECK(t.knocked_over);
    CHECK(t.object_world.z() == Approx(0.5 * sideways.object.height_m));  // on the floor
    CHECK(t.object_world.y() > 0.2);                                      // beyond the stand
    CHECK(t.blocked_steps > 0);                                           // the stand stays in the way
  }
  SECTION("head on: the palm meets the object; slowly it stops the base, faster it knocks the object over") {
    auto p = facing_object(-0.5);  // the object's axis 1 m ahead of the base, its 9 cm side along the jaws
    p.body.knock_over_speed_m_s = 0.5;
    as::sim::World slow(p);
    drive(slow, {0.1, 0.0, 0.0}, 200);
    const auto t = slow.truth();
    CHECK_FALSE(t.knocked_over);
    CHECK(t.blocked_steps > 30);  // 0.6 m at 10 cm/s: about 155 of the 200 frames
    const double palm = t.robot.x_m + p.robot.gripper_palm_x_m;
    CHECK(palm < -p.object.semi_axis_y_m + 1e-9);
    CHECK(palm > -p.object.semi_axis_y_m - 0.005);
    p.body.knock_over_speed_m_s = as::sim::BodyParameters{}.knock_over_speed_m_s;
    as::sim::World fast(p);
    drive(fast, {0.1, 0.0, 0.0}, 200);
    CHECK(fast.truth().knocked_over);
  }
  SECTION("the wide side between the jaws, off the centre line: a jaw knocks the object over") {
    auto p = facing_object(-0.2);
    p.object_pose = {0.0, 0.04, 0.0};  // 9 cm across the jaws, 4 cm to the left: the left jaw's inner face is at 6.5 cm
    as::sim::World world(p);
    drive(world, {0.1, 0.0, 0.0}, 60);
    CHECK(world.truth().knocked_over);
  }
  SECTION("a contact kept is left only away from the obstacle") {
    auto p = sideways;
    p.robot_start = {0.0, -0.25, 0.0};  // started overlapping the stand by 3 cm
    as::sim::World world(p);
    drive(world, {0.0, 0.1, 0.0}, 20);  // further in: stopped
    CHECK(world.truth().robot.y_m == Approx(-0.25));
    CHECK(world.truth().blocked_steps > 0);
    drive(world, {0.0, -0.1, 0.0}, 20);  // out: free
    CHECK(world.truth().robot.y_m < -0.27);
  }
  SECTION("an object knocked over near a wall falls where it stands") {
    auto p = sideways;
    p.object_pose = {0.0, 4.3, 0.0};
    p.robot_start = {0.0, 3.3, 0.0};
    as::sim::World world(p);
    drive(world, {0.0, 0.2, 0.0}, 200);
    CHECK(world.truth().knocked_over);
    CHECK(world.truth().object_world.y() == Approx(4.3));
  }
  SECTION("ideal bodies: the base drives through the stand") {
    auto p = sideways;
    p.body = as::sim::BodyParameters::ideal();
    as::sim::World world(p);
    drive(world, {0.0, 0.2, 0.0}, 200);
    const auto t = world.truth();
    CHECK_FALSE(t.knocked_over);
    CHECK(t.blocked_steps == 0);
    CHECK(t.robot.y_m > 0.0);
  }
  SECTION("bad parameters are refused") {
    auto p = facing_object(0.08);
    p.body.jaw_open_half_gap_m = 0.001;
    CHECK_THROWS(as::sim::World(p));
    p = facing_object(0.08);
    p.body.knock_over_speed_m_s = std::nan("");
    CHECK_THROWS(as::sim::World(p));
  }
}
