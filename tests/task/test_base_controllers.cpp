// The base controllers as pure functions, and closed on a kinematic base: each one reaches its
// goal from scripted beliefs, within its tolerances and limits.
#include <catch2/catch.hpp>

#include "activesense/task/base_controllers.hpp"

namespace as = activesense;
using as::core::deg_to_rad;
using as::hw::Pose2;

namespace {

// A holonomic base following the commanded velocity exactly for dt (the velocity in its frame).
Pose2 integrate(const Pose2& pose, const as::hw::BaseVelocity& v, double dt) {
  return as::task::compose(pose, {v.vx_m_s * dt, v.vy_m_s * dt, v.omega_rad_s * dt});
}

// A world point in the base frame at `pose`.
Eigen::Vector3d in_base(const Pose2& pose, const Eigen::Vector2d& world) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const Eigen::Vector2d d = world - Eigen::Vector2d(pose.x_m, pose.y_m);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), 0.0};
}

}  // namespace

TEST_CASE("base controllers: compose moves in the base frame and wraps the yaw") {
  const Pose2 p = as::task::compose({1.0, 2.0, deg_to_rad(90.0)}, {0.5, 0.0, deg_to_rad(100.0)});
  CHECK(p.x_m == Approx(1.0).margin(1e-12));
  CHECK(p.y_m == Approx(2.5));
  CHECK(p.yaw_rad == Approx(deg_to_rad(-170.0)));
}

TEST_CASE("base controllers: the approach turns first, drives within its bearing and stops facing at the distance") {
  const as::task::ApproachParameters p;
  // Far off to the left: turn only, toward it, at the turn-rate limit.
  auto a = as::task::approach_command(p, deg_to_rad(40.0), 1.0);
  CHECK(a.command.velocity.vx_m_s == 0.0);
  CHECK(a.command.velocity.omega_rad_s == Approx(p.max_omega_rad_s));
  CHECK_FALSE(a.facing);
  CHECK_FALSE(a.command.done);
  // Nearly ahead, far: drive at the speed limit, turn by the gain.
  a = as::task::approach_command(p, deg_to_rad(-5.0), 2.0);
  CHECK(a.command.velocity.vx_m_s == Approx(p.max_speed_m_s));
  CHECK(a.command.velocity.omega_rad_s == Approx(p.turn_gain_per_s * deg_to_rad(-5.0)));
  // Too close: back off by the gain.
  a = as::task::approach_command(p, 0.0, -0.1);
  CHECK(a.command.velocity.vx_m_s == Approx(-p.distance_gain_per_s * 0.1));
  CHECK(a.facing);
  // At the distance but not facing: not done.
  a = as::task::approach_command(p, deg_to_rad(2.0), 0.0);
  CHECK_FALSE(a.command.done);
  // Facing at the distance: done, standing.
  a = as::task::approach_command(p, deg_to_rad(0.5), 0.01);
  CHECK(a.command.done);
  CHECK(a.command.velocity.vx_m_s == 0.0);
  CHECK(a.command.velocity.omega_rad_s == 0.0);
}

TEST_CASE("base controllers: closed on a base, the approach ends facing the target at the goal distance") {
  const as::task::ApproachParameters p;
  const Eigen::Vector2d target(2.0, 1.5);
  const double goal = 1.0;
  Pose2 pose{0.0, 0.0, deg_to_rad(-30.0)};
  bool done = false;
  int frames = 0;
  for (; frames < 2000 && !done; ++frames) {
    const Eigen::Vector3d t = in_base(pose, target);
    const auto a = as::task::approach_command(p, std::atan2(t.y(), t.x()), std::hypot(t.x(), t.y()) - goal);
    CHECK(std::abs(a.command.velocity.vx_m_s) <= p.max_speed_m_s);
    CHECK(std::abs(a.command.velocity.omega_rad_s) <= p.max_omega_rad_s);
    done = a.command.done;
    pose = integrate(pose, a.command.velocity, 0.04);
  }
  REQUIRE(done);
  const Eigen::Vector3d t = in_base(pose, target);
  CHECK(std::abs(std::atan2(t.y(), t.x())) < p.facing_tolerance_rad);
  CHECK(std::abs(std::hypot(t.x(), t.y()) - goal) < p.distance_tolerance_m);
  CHECK(frames < 400);  // 2.5 m at 0.25 m/s and the turn: about 12 s
}

TEST_CASE("base controllers: the circle moves around the target by the action, at its radius, facing it") {
  for (const double action_deg : {-120.0, -30.0, 45.0, 170.0}) {
    INFO("action " << action_deg << " deg");
    const as::task::CircleParameters p;
    const Eigen::Vector2d target(1.0, 0.0);
    Pose2 pose{0.0, 0.0, 0.0};
    const as::task::CircleController circle(p, deg_to_rad(action_deg), pose.yaw_rad, 0.0, 1.0);
    bool done = false;
    int frames = 0;
    double worst_radius_error = 0.0;
    for (; frames < 3000 && !done; ++frames) {
      const Eigen::Vector3d t = in_base(pose, target);
      const double bearing = std::atan2(t.y(), t.x()), radius = std::hypot(t.x(), t.y());
      const auto c = circle.step(pose.yaw_rad, bearing, radius);
      done = c.done;
      worst_radius_error = std::max(worst_radius_error, std::abs(radius - 1.0));
      CHECK(std::abs(c.velocity.vy_m_s) <= p.max_speed_m_s);
      CHECK(std::abs(c.velocity.omega_rad_s) <= p.max_omega_rad_s);
      pose = integrate(pose, c.velocity, 0.04);
    }
    REQUIRE(done);
    // Seen from above, the base moved clockwise around the target by the action (so the
    // object's pose relative to the base's heading grows by the action); it started at pi.
    const double around = std::atan2(pose.y_m - target.y(), pose.x_m - target.x());
    CHECK(std::abs(as::core::wrap_pi(as::core::wrap_pi(around - M_PI) + deg_to_rad(action_deg))) < deg_to_rad(1.5));
    const Eigen::Vector3d t = in_base(pose, target);
    CHECK(std::abs(std::atan2(t.y(), t.x())) < deg_to_rad(3.0));  // facing it
    CHECK(worst_radius_error < 0.05);
    CHECK(circle.travelled_rad(pose.yaw_rad, std::atan2(t.y(), t.x())) == Approx(-deg_to_rad(action_deg)).margin(p.arrival_tolerance_rad));
  }
}

TEST_CASE("base controllers: the final approach centres the surface at the grip distance") {
  const as::task::FinalApproachParameters p;
  const Eigen::Vector2d surface(0.9, 0.08);
  Pose2 pose{0.0, 0.0, deg_to_rad(3.0)};
  bool done = false;
  for (int i = 0; i < 2000 && !done; ++i) {
    const auto c = as::task::final_approach_command(p, in_base(pose, surface));
    CHECK(std::abs(c.velocity.vx_m_s) <= p.max_forward_m_s);
    CHECK(std::abs(c.velocity.vy_m_s) <= p.max_lateral_m_s);
    CHECK(std::abs(c.velocity.omega_rad_s) <= p.max_omega_rad_s);
    done = c.done;
    pose = integrate(pose, c.velocity, 0.04);
  }
  REQUIRE(done);
  const Eigen::Vector3d s = in_base(pose, surface);
  CHECK(std::abs(s.x() - p.grip_surface_x_m) < p.position_tolerance_m);
  CHECK(std::abs(s.y()) < p.position_tolerance_m);
}

TEST_CASE("base controllers: a relative move reaches its goal, within its speed, slowing down in time") {
  const as::task::RelativeMoveParameters p;
  const Pose2 start{1.0, -0.5, deg_to_rad(30.0)};
  const as::task::RelativeMove move(p, start, {-0.5, 0.1, deg_to_rad(10.0)});
  Pose2 pose = start;
  bool done = false;
  int frames = 0;
  for (; frames < 2000 && !done; ++frames) {
    const auto c = move.step(pose);
    const double speed = std::hypot(c.velocity.vx_m_s, c.velocity.vy_m_s);
    CHECK(speed <= p.max_speed_m_s + 1e-12);
    // Never faster than what the deceleration can stop within the remaining distance.
    const double remaining = std::hypot(move.goal().x_m - pose.x_m, move.goal().y_m - pose.y_m);
    CHECK(speed <= std::sqrt(2.0 * p.deceleration_m_s2 * remaining) + 1e-12);
    done = c.done;
    pose = integrate(pose, c.velocity, 0.01);
  }
  REQUIRE(done);
  CHECK(std::hypot(pose.x_m - move.goal().x_m, pose.y_m - move.goal().y_m) < p.position_tolerance_m);
  CHECK(std::abs(as::core::wrap_pi(pose.yaw_rad - move.goal().yaw_rad)) < p.yaw_tolerance_rad);
  // The goal is the displacement in the start's base frame.
  const Pose2 expected = as::task::compose(start, {-0.5, 0.1, deg_to_rad(10.0)});
  CHECK(move.goal().x_m == expected.x_m);
  CHECK(move.goal().y_m == expected.y_m);
}

TEST_CASE("base controllers: bad parameters and non-finite starts are refused") {
  as::task::ApproachParameters a;
  a.turn_gain_per_s = 0.0;
  CHECK_THROWS_AS(a.validate(), as::core::InvalidArgument);
  as::task::CircleParameters c;
  c.arrival_tolerance_rad = std::nan("");
  CHECK_THROWS_AS(as::task::CircleController(c, 1.0, 0.0, 0.0, 1.0), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::task::CircleController({}, std::nan(""), 0.0, 0.0, 1.0), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::task::CircleController({}, 1.0, 0.0, 0.0, 0.0), as::core::InvalidArgument);
  as::task::FinalApproachParameters f;
  f.max_lateral_m_s = -1.0;
  CHECK_THROWS_AS(f.validate(), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::task::RelativeMove({}, {0.0, 0.0, 0.0}, {std::nan(""), 0.0, 0.0}), as::core::InvalidArgument);
}
