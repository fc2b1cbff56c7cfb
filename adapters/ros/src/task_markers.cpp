#include "activesense/ros/task_markers.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/estimation/consistency.hpp"

namespace activesense::ros {

namespace {

visualization_msgs::Marker marker(const std_msgs::Header& header, const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

void colour(visualization_msgs::Marker& m, float r, float g, float b, float a) {
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

}  // namespace

Eigen::Vector2d CirclePath::at(double fraction) const {
  const double angle = start_angle_rad + fraction * sweep_rad;
  return centre_m + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

CirclePath circle_path(const hw::Pose2& base_in_odom, const Eigen::Vector3d& target_in_base, double action_rad) {
  if (!base_in_odom.all_finite() || !target_in_base.allFinite() || !std::isfinite(action_rad)) {
    throw core::InvalidArgument("circle_path: the base's pose, the target and the action must be finite");
  }
  const Eigen::Vector2d in_base = target_in_base.head<2>();
  if (!(in_base.norm() > 0.0)) throw core::InvalidArgument("circle_path: the target is on the base's centre");
  const Eigen::Rotation2Dd yaw(base_in_odom.yaw_rad);
  const Eigen::Vector2d base(base_in_odom.x_m, base_in_odom.y_m);
  CirclePath path;
  path.centre_m = base + yaw * in_base;
  path.radius_m = in_base.norm();
  const Eigen::Vector2d from_centre = base - path.centre_m;
  path.start_angle_rad = std::atan2(from_centre.y(), from_centre.x());
  path.sweep_rad = -core::wrap_pi(action_rad);  // CircleController: the pose changes by the action
  return path;
}

std::optional<visualization_msgs::Marker> covariance_ellipsoid(const Eigen::Vector3d& mean,
                                                               const Eigen::Matrix3d& covariance, double probability) {
  if (!mean.allFinite() || !covariance.allFinite()) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (covariance + covariance.transpose()));
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  const double k = std::sqrt(estimation::chi_square_quantile(probability, 3));
  std_msgs::Header none;
  auto m = marker(none, "", 0, visualization_msgs::Marker::SPHERE);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues().cwiseMax(0.0);
  m.scale.x = 2.0 * k * std::sqrt(eigenvalues[0]);
  m.scale.y = 2.0 * k * std::sqrt(eigenvalues[1]);
  m.scale.z = 2.0 * k * std::sqrt(eigenvalues[2]);
  const Eigen::Quaterniond q(axes);
  m.pose.orientation.x = q.x();
  m.pose.orientation.y = q.y();
  m.pose.orientation.z = q.z();
  m.pose.orientation.w = q.w();
  m.pose.position = point(mean.x(), mean.y(), mean.z());
  return m;
}

visualization_msgs::MarkerArray target_markers(const Eigen::Vector3d& position, const Eigen::Matrix3d& covariance,
                                               const std_msgs::Header& header) {
  visualization_msgs::MarkerArray markers;
  if (!position.allFinite()) return markers;
  auto centre = marker(header, "target", 0, visualization_msgs::Marker::SPHERE);
  centre.pose.position = point(position.x(), position.y(), position.z());
  centre.scale.x = centre.scale.y = centre.scale.z = 0.02;
  colour(centre, 1.0f, 0.55f, 0.0f, 1.0f);
  markers.markers.push_back(centre);
  if (auto ellipsoid = covariance_ellipsoid(position, covariance, 0.95)) {
    ellipsoid->header = header;
    ellipsoid->ns = "target";
    ellipsoid->id = 1;
    colour(*ellipsoid, 1.0f, 0.55f, 0.0f, 0.3f);
    markers.markers.push_back(*ellipsoid);
  }
  return markers;
}

visualization_msgs::MarkerArray grip_plan_markers(const CirclePath& path, const std_msgs::Header& header,
                                                  double height_m) {
  visualization_msgs::MarkerArray markers;
  auto strip = marker(header, "grip_plan", 0, visualization_msgs::Marker::LINE_STRIP);
  // A point every 2 degrees of the sweep, at least two.
  const int segments = std::max(1, int(std::ceil(std::abs(path.sweep_rad) / core::deg_to_rad(2.0))));
  for (int i = 0; i <= segments; ++i) {
    const Eigen::Vector2d p = path.at(double(i) / segments);
    strip.points.push_back(point(p.x(), p.y(), height_m));
  }
  strip.scale.x = 0.01;
  colour(strip, 0.1f, 0.6f, 1.0f, 1.0f);
  markers.markers.push_back(strip);
  auto approach = marker(header, "grip_plan", 1, visualization_msgs::Marker::ARROW);
  const Eigen::Vector2d end = path.at(1.0);
  approach.points = {point(end.x(), end.y(), height_m), point(path.centre_m.x(), path.centre_m.y(), height_m)};
  approach.scale.x = 0.02;  // shaft diameter
  approach.scale.y = 0.05;  // head diameter
  approach.scale.z = 0.08;  // head length
  colour(approach, 0.1f, 0.8f, 0.2f, 1.0f);
  markers.markers.push_back(approach);
  return markers;
}

visualization_msgs::MarkerArray clear_markers() {
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker all;
  all.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(all);
  return markers;
}

}  // namespace activesense::ros
