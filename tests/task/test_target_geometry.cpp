// The tracked surface point and the object's axis behind it.
#include <catch2/catch.hpp>

#include "activesense/task/target_geometry.hpp"

namespace as = activesense;

TEST_CASE("target geometry: the axis lies the radius behind the surface, horizontally, and back again") {
  const Eigen::Vector3d surface(0.6, 0.8, -0.3);
  const Eigen::Vector3d axis = as::task::axis_behind(surface, 0.05);
  CHECK((axis - Eigen::Vector3d(0.63, 0.84, -0.3)).norm() < 1e-12);
  CHECK((as::task::surface_in_front(axis, 0.05) - surface).norm() < 1e-12);
  CHECK(as::task::axis_distance(surface, 0.05) == Approx(1.05));
  // On the vertical axis the direction is forward.
  CHECK(as::task::horizontal_unit(Eigen::Vector3d(0.0, 0.0, 1.0)) == Eigen::Vector3d::UnitX());
}

TEST_CASE("target geometry: the axis behind a turned material point is the point turned back") {
  const double r = 0.04;
  const Eigen::Vector3d axis(1.0, 0.2, 0.1);
  // Not turned: straight behind.
  const Eigen::Vector3d front = as::task::surface_in_front(axis, r);
  CHECK((as::task::axis_behind_turned(front, r, 0.0) - as::task::axis_behind(front, r)).norm() < 1e-15);
  for (const double turned : {-0.8, -0.3, 0.3, 0.8}) {
    // The material point that faced the origin, turned with the object about its axis.
    const Eigen::Vector3d point = axis + Eigen::AngleAxisd(turned, Eigen::Vector3d::UnitZ()) * (front - axis);
    const Eigen::Vector3d found = as::task::axis_behind_turned(point, r, turned);
    INFO("turned " << turned << ": found " << found.transpose());
    // Exact but for the line of sight to the point instead of to the axis, which differ by about
    // r |sin(turned)| / (d - r) at the horizontal distance d.
    const double d = std::hypot(axis.x(), axis.y());
    CHECK((found - axis).norm() < 1.1 * r * r * std::abs(std::sin(turned)) / (d - r));
    CHECK(found.z() == axis.z());
    // Straight behind the turned point misses the axis by about r * |sin(turned)| sideways.
    CHECK((as::task::axis_behind(point, r) - axis).norm() > 0.5 * r * std::abs(std::sin(turned)));
  }
}
