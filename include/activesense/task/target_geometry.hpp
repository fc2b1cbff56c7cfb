#pragma once
/// \file
/// The tracked point and the object's axis. The trackers follow a point on the object's
/// surface facing the robot; the object's vertical axis lies `radius` behind it, horizontally
/// along the line of sight (a nominal radius: the object need not be round).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace activesense::task {

/// The horizontal unit vector toward `p` (x forward when `p` is on the vertical axis).
inline Eigen::Vector3d horizontal_unit(const Eigen::Vector3d& p) {
  const double n = std::hypot(p.x(), p.y());
  return n > 1e-9 ? Eigen::Vector3d(p.x() / n, p.y() / n, 0.0) : Eigen::Vector3d::UnitX();
}

/// The point on the object's axis behind a surface point seen from the origin.
inline Eigen::Vector3d axis_behind(const Eigen::Vector3d& surface, double radius_m) {
  return surface + radius_m * horizontal_unit(surface);
}

/// The axis behind a material point of the surface that faced the origin before the object
/// turned by `turned_rad` about its vertical axis (counter-clockwise seen from above, in this
/// frame): the point-to-axis vector turned with it. A robot that circled the object
/// counter-clockwise by alpha, facing it, sees it turned by -alpha.
inline Eigen::Vector3d axis_behind_turned(const Eigen::Vector3d& surface, double radius_m, double turned_rad) {
  return surface + radius_m * (Eigen::AngleAxisd(turned_rad, Eigen::Vector3d::UnitZ()) * horizontal_unit(surface));
}

/// The surface point facing the origin in front of a point on the object's axis.
inline Eigen::Vector3d surface_in_front(const Eigen::Vector3d& axis, double radius_m) {
  return axis - radius_m * horizontal_unit(axis);
}

/// The horizontal distance from the origin to the axis behind a surface point.
inline double axis_distance(const Eigen::Vector3d& surface, double radius_m) {
  return std::hypot(surface.x(), surface.y()) + radius_m;
}

}  // namespace activesense::task
