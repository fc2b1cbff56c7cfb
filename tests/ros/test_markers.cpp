// The task's rviz markers: the covariance ellipsoid is the covariance (its axes and lengths give
// the matrix back), and the planned circle is the one task::CircleController drives (a base that
// follows the controller's commands ends where the path ends).
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "activesense/estimation/consistency.hpp"
#include "activesense/ros/task_markers.hpp"
#include "activesense/task/base_controllers.hpp"

namespace as = activesense;

TEST_CASE("markers: the ellipsoid's axes and lengths give the covariance back") {
  Eigen::Matrix3d a;
  a << 0.03, 0.01, -0.02, 0.0, 0.02, 0.015, 0.01, -0.01, 0.05;
  const Eigen::Matrix3d covariance = a * a.transpose();
  const Eigen::Vector3d mean(1.5, -0.2, 0.3);
  const auto m = as::ros::covariance_ellipsoid(mean, covariance, 0.95);
  REQUIRE(m);
  CHECK(m->type == visualization_msgs::Marker::SPHERE);
  CHECK(m->pose.position.x == mean.x());
  CHECK(m->pose.position.z == mean.z());
  const auto& o = m->pose.orientation;
  const Eigen::Matrix3d r = Eigen::Quaterniond(o.w, o.x, o.y, o.z).toRotationMatrix();
  const double k2 = as::estimation::chi_square_quantile(0.95, 3);
  const Eigen::Vector3d variances =
      Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z).cwiseAbs2() / (4.0 * k2);
  const Eigen::Matrix3d back = r * variances.asDiagonal() * r.transpose();
  CHECK((back - covariance).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(std::abs(Eigen::Quaterniond(o.w, o.x, o.y, o.z).norm() - 1.0) < 1e-12);

  // Rounding below zero counts as zero; not finite: no marker.
  Eigen::Matrix3d flat = Eigen::Vector3d(1e-4, 4e-4, -1e-20).asDiagonal();
  const auto thin = as::ros::covariance_ellipsoid(mean, flat, 0.95);
  REQUIRE(thin);
  CHECK(std::min({thin->scale.x, thin->scale.y, thin->scale.z}) == 0.0);
  flat(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(as::ros::covariance_ellipsoid(mean, flat, 0.95));
  CHECK_FALSE(as::ros::covariance_ellipsoid(Eigen::Vector3d::Constant(NAN), covariance, 0.95));
  std_msgs::Header header;
  header.frame_id = "activesense_head";
  const auto markers = as::ros::target_markers(mean, flat, header);
  REQUIRE(markers.markers.size() == 1);  // the point without its ellipsoid
  CHECK(markers.markers[0].header.frame_id == "activesense_head");
  CHECK(as::ros::target_markers(mean, covariance, header).markers.size() == 2);
}

TEST_CASE("markers: the planned circle is the one the circle controller drives") {
  for (const double action_deg : {70.0, -110.0, 200.0}) {
    const as::hw::Pose2 start{0.8, -0.4, as::core::deg_to_rad(30.0)};
    const Eigen::Vector3d target_in_base(1.1, 0.05, -0.6);
    const double action = as::core::deg_to_rad(action_deg);
    const as::ros::CirclePath path = as::ros::circle_path(start, target_in_base, action);
    CHECK((path.at(0.0) - Eigen::Vector2d(start.x_m, start.y_m)).norm() < 1e-12);
    CHECK(path.radius_m == Approx(std::hypot(1.1, 0.05)));
    CHECK(path.sweep_rad == Approx(-as::core::wrap_pi(action)));

    // A base that does what the controller says, 100 steps per second, the target fixed in odom.
    const as::task::CircleParameters parameters;
    const auto bearing_and_radius = [&](const as::hw::Pose2& pose) {
      const Eigen::Vector2d d = Eigen::Rotation2Dd(-pose.yaw_rad) * (path.centre_m - Eigen::Vector2d(pose.x_m, pose.y_m));
      return std::pair<double, double>{std::atan2(d.y(), d.x()), d.norm()};
    };
    const auto [bearing0, radius0] = bearing_and_radius(start);
    // As the task starts it (GrippingTask::start_circle): the action wrapped to (-pi, pi].
    const as::task::CircleController circle(parameters, as::core::wrap_pi(action), start.yaw_rad, bearing0, radius0);
    as::hw::Pose2 pose = start;
    bool done = false;
    for (int i = 0; i < 100 * 120 && !done; ++i) {
      const auto [bearing, radius] = bearing_and_radius(pose);
      const auto command = circle.step(pose.yaw_rad, bearing, radius);
      done = command.done;
      const double dt = 0.01;
      const Eigen::Vector2d v = Eigen::Rotation2Dd(pose.yaw_rad) * Eigen::Vector2d(command.velocity.vx_m_s, command.velocity.vy_m_s);
      pose = {pose.x_m + dt * v.x(), pose.y_m + dt * v.y(), pose.yaw_rad + dt * command.velocity.omega_rad_s};
    }
    INFO("action " << action_deg << " deg");
    REQUIRE(done);
    // The controller keeps the radius within its gain's reach and stops within 0.5 degrees.
    CHECK((Eigen::Vector2d(pose.x_m, pose.y_m) - path.at(1.0)).norm() < 0.03);

    std_msgs::Header header;
    header.frame_id = "odom";
    const auto markers = as::ros::grip_plan_markers(path, header);
    REQUIRE(markers.markers.size() == 2);
    const auto& strip = markers.markers[0];
    CHECK(strip.type == visualization_msgs::Marker::LINE_STRIP);
    CHECK(strip.points.front().x == Approx(start.x_m));
    CHECK(strip.points.back().x == Approx(path.at(1.0).x()));
    CHECK(strip.points.size() >= std::size_t(std::abs(path.sweep_rad) / as::core::deg_to_rad(2.0)));
    const auto& arrow = markers.markers[1];
    CHECK(arrow.type == visualization_msgs::Marker::ARROW);
    CHECK(arrow.points[1].x == path.centre_m.x());
    CHECK(arrow.points[1].y == path.centre_m.y());
  }
  CHECK_THROWS_AS(as::ros::circle_path({0, 0, 0}, Eigen::Vector3d(0, 0, 1), 0.5), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::ros::circle_path({0, 0, NAN}, Eigen::Vector3d(1, 0, 0), 0.5), as::core::InvalidArgument);
  CHECK(as::ros::clear_markers().markers.at(0).action == visualization_msgs::Marker::DELETEALL);
}
