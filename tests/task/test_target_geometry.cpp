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
