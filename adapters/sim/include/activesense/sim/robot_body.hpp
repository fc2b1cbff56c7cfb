#pragma once
/// \file
/// The robot's own bodies (issue #19, item 9): the gripper that the cameras see in the final
/// approach (a palm and two jaws, boxes at the grip height, opening and closing) and the
/// footprint of the base, which the stand stops; a gripper or base that meets the standing object
/// or its stand faster than a nudge (1 cm/s) knocks the object off the stand. The paper's robot
/// (section 3.2, Fig. 6) grips from the front with the gripper in view of the cameras.

#include <vector>

#include <Eigen/Geometry>

#include "activesense/hw/base.hpp"

namespace activesense::sim {

/// A box: its frame's pose (the box centred at its origin, its edges along its axes) and its
/// half sizes; grey level `albedo` under the nominal light.
struct BodyBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
  double albedo = 60.0;
};

/// The robot's bodies. Base frame (REP 103): x forward, y left, z up from the floor. The jaws
/// reach from the palm (RobotParameters::gripper_palm_x_m) to the mouth (gripper_mouth_x_m).
/// Defaults: a 50 cm x 44 cm base; a dark grey gripper whose jaws, 4 cm tall and 1.2 cm thick,
/// open to 13 cm (the object is 6 cm x 9 cm across) at 62 cm above the floor (the object's lower
/// half: it stands from 55 to 77 cm). The base's front lies 67 degrees below the cameras'
/// horizon, outside every view the task takes: it is not drawn. ideal(): no bodies drawn, no
/// collisions (the world before issue #19's item 9).
struct BodyParameters {
  bool visible = true;     ///< the gripper drawn in the cameras' images
  bool collisions = true;  ///< the base and gripper stopped by the stand and the object
  double base_front_x_m = 0.25;
  double base_back_x_m = -0.25;
  double base_half_width_m = 0.22;
  double gripper_height_m = 0.62;     ///< the jaws' centre above the floor, the gripper lowered
  double jaw_height_m = 0.04;
  double jaw_thickness_m = 0.012;
  double jaw_open_half_gap_m = 0.065;  ///< each jaw's inner face from the centre line when open
  double jaw_closed_half_gap_m = 0.004;  ///< closed on nothing
  double palm_depth_m = 0.03;          ///< the palm's thickness behind gripper_palm_x_m
  double knock_over_speed_m_s = 0.01;  ///< a contact faster than this knocks the object off the stand
  double albedo = 60.0;                ///< the gripper's grey level under the nominal light

  static BodyParameters ideal() {
    BodyParameters p;
    p.visible = false;
    p.collisions = false;
    return p;
  }
  void validate() const;
};

/// The gripper's palm and two jaws in the base frame, the jaws' inner faces `half_gap_m` from
/// the centre line, raised by `lift_m`.
std::vector<BodyBox> gripper_boxes(const BodyParameters& body, double palm_x_m, double mouth_x_m, double half_gap_m,
                                   double lift_m);

/// A standing elliptical cylinder's cross-section in the plane: its axis, semi-axes along its
/// own x and y, and its yaw.
struct Ellipse {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double semi_x_m = 0.0, semi_y_m = 0.0, yaw_rad = 0.0;
};

/// Whether the box's footprint (its x-y rectangle; the box's pose a rotation about z) overlaps
/// the ellipse. Exact: the rectangle mapped to the frame in which the ellipse is the unit
/// circle is a parallelogram, which meets the circle when it holds its centre or an edge comes
/// within 1 of it. core::InvalidArgument for a box without area, an ellipse without positive
/// semi-axes, or non-finite values.
bool footprint_meets(const BodyBox& box, const Ellipse& ellipse);

/// The base's footprint as a box at the base's pose `base` (world frame), 1 m tall.
BodyBox base_footprint(const BodyParameters& body, const hw::Pose2& base);

/// The ellipse's half extent along the direction at `direction_rad` (its support function):
/// the half gap of jaws that close along that direction on it.
double half_extent_along(const Ellipse& ellipse, double direction_rad);

}  // namespace activesense::sim
