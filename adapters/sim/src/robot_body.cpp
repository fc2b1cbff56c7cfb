#include "activesense/sim/robot_body.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "activesense/core/check.hpp"

namespace activesense::sim {

void BodyParameters::validate() const {
  core::require(base_front_x_m > base_back_x_m, "base_front_x_m", base_front_x_m, "must be ahead of base_back_x_m");
  core::require_positive("base_half_width_m", base_half_width_m);
  core::require_positive("gripper_height_m", gripper_height_m);
  core::require_positive("jaw_height_m", jaw_height_m);
  core::require_positive("jaw_thickness_m", jaw_thickness_m);
  core::require_positive("palm_depth_m", palm_depth_m);
  core::require(jaw_closed_half_gap_m >= 0.0 && jaw_open_half_gap_m > jaw_closed_half_gap_m, "jaw_open_half_gap_m",
                jaw_open_half_gap_m, "must be above jaw_closed_half_gap_m, which must not be negative");
  core::require(knock_over_speed_m_s >= 0.0 && std::isfinite(knock_over_speed_m_s), "knock_over_speed_m_s",
                knock_over_speed_m_s, "must be finite and not negative");
  core::require(albedo >= 0.0 && albedo <= 255.0, "albedo", albedo, "must be in [0, 255]");
}

std::vector<BodyBox> gripper_boxes(const BodyParameters& body, double palm_x_m, double mouth_x_m, double half_gap_m,
                                   double lift_m) {
  const double z = body.gripper_height_m + lift_m, h = 0.5 * body.jaw_height_m, t = body.jaw_thickness_m;
  const double back = palm_x_m - body.palm_depth_m;
  const auto box = [&](double x0, double x1, double y0, double y1) {
    BodyBox b;
    b.pose.translation() = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
    b.half_size_m = Eigen::Vector3d(0.5 * (x1 - x0), 0.5 * (y1 - y0), h);
    b.albedo = body.albedo;
    return b;
  };
  const double outer = half_gap_m + t;
  // The palm spans the jaws' outer faces; each jaw runs from the palm's back to the mouth.
  return {box(back, palm_x_m, -outer, outer), box(back, mouth_x_m, half_gap_m, outer),
          box(back, mouth_x_m, -outer, -half_gap_m)};
}

bool footprint_meets(const BodyBox& box, const Ellipse& ellipse) {
  core::require(box.half_size_m.x() > 0.0 && box.half_size_m.y() > 0.0 && box.pose.matrix().allFinite(), "box",
                box.half_size_m.head<2>().minCoeff(), "must have positive half sizes and a finite pose");
  core::require(ellipse.semi_x_m > 0.0 && ellipse.semi_y_m > 0.0 && ellipse.centre.allFinite() &&
                    std::isfinite(ellipse.yaw_rad),
                "ellipse", std::min(ellipse.semi_x_m, ellipse.semi_y_m), "must have positive semi-axes and be finite");
  // The rectangle's corners in the world's plane, then in the ellipse's unit-circle frame.
  const Eigen::Matrix2d box_rotation = box.pose.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2d centre = box.pose.translation().head<2>();
  const double c = std::cos(ellipse.yaw_rad), s = std::sin(ellipse.yaw_rad);
  std::array<Eigen::Vector2d, 4> q;
  const std::array<Eigen::Vector2d, 4> signs{Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                                             Eigen::Vector2d(-1, 1)};
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d corner =
        centre + box_rotation * signs[i].cwiseProduct(box.half_size_m.head<2>()) - ellipse.centre;
    q[i] = Eigen::Vector2d((c * corner.x() + s * corner.y()) / ellipse.semi_x_m,
                           (-s * corner.x() + c * corner.y()) / ellipse.semi_y_m);
  }
  // The origin inside the parallelogram: on the same side of every edge.
  bool inside = true;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = q[i], b = q[(i + 1) % 4];
    const double cross = (b - a).x() * (-a).y() - (b - a).y() * (-a).x();
    inside = inside && cross >= 0.0;
  }
  if (inside) return true;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = q[i], e = q[(i + 1) % 4] - q[i];
    const double along = std::clamp(-a.dot(e) / e.squaredNorm(), 0.0, 1.0);
    if ((a + along * e).squaredNorm() <= 1.0) return true;
  }
  return false;
}

BodyBox base_footprint(const BodyParameters& body, const hw::Pose2& base) {
  BodyBox b;
  b.pose = Eigen::Translation3d(base.x_m, base.y_m, 0.5) * Eigen::AngleAxisd(base.yaw_rad, Eigen::Vector3d::UnitZ());
  b.pose.translate(Eigen::Vector3d(0.5 * (body.base_front_x_m + body.base_back_x_m), 0.0, 0.0));
  b.half_size_m = Eigen::Vector3d(0.5 * (body.base_front_x_m - body.base_back_x_m), body.base_half_width_m, 0.5);
  return b;
}

double half_extent_along(const Ellipse& ellipse, double direction_rad) {
  const double a = ellipse.semi_x_m * std::cos(direction_rad - ellipse.yaw_rad);
  const double b = ellipse.semi_y_m * std::sin(direction_rad - ellipse.yaw_rad);
  return std::hypot(a, b);
}

}  // namespace activesense::sim
