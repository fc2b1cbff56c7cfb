#pragma once
/// \file
/// The base's motions of the gripping task (section 2.3, Fig. 6) as pure controllers: the
/// target's estimate (in the base frame) and the odometry in, a velocity command and "done" out.
/// Nothing here reads a device or a clock; each controller is called once per frame. Gains are
/// per second (a velocity per unit of error), angles in radians, lengths in metres.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/hw/base.hpp"

namespace activesense::task {

/// A controller's output for one frame.
struct BaseCommand {
  hw::BaseVelocity velocity;  ///< zero once done
  bool done = false;          ///< the motion's goal is reached
};

// ------------------------------------------------------------------------------ approach

/// Approach: turn toward the target and drive until the head-to-axis distance is the goal
/// (the classifier's training distance).
struct ApproachParameters {
  double turn_gain_per_s = 2.0;                         ///< omega = gain * bearing
  double distance_gain_per_s = 0.8;                     ///< forward speed = gain * distance error
  double drive_within_rad = core::deg_to_rad(15.0);     ///< drive forward only while the bearing is within this
  double facing_tolerance_rad = core::deg_to_rad(1.0);  ///< facing the target: |bearing| below this
  double distance_tolerance_m = 0.02;                   ///< at the goal distance: |error| below this
  double max_speed_m_s = 0.25;
  double max_omega_rad_s = 0.6;

  void validate() const {
    core::require_positive("approach.turn_gain_per_s", turn_gain_per_s);
    core::require_positive("approach.distance_gain_per_s", distance_gain_per_s);
    core::require_positive("approach.drive_within_rad", drive_within_rad);
    core::require_positive("approach.facing_tolerance_rad", facing_tolerance_rad);
    core::require_positive("approach.distance_tolerance_m", distance_tolerance_m);
    core::require_positive("approach.max_speed_m_s", max_speed_m_s);
    core::require_positive("approach.max_omega_rad_s", max_omega_rad_s);
  }
};

/// The approach's command; `facing` is reported apart (the measure phase starts on it).
struct ApproachCommand {
  BaseCommand command;  ///< done: facing the target at the goal distance
  bool facing = false;
};

/// One frame of the approach: `bearing_rad` of the target from the base's heading,
/// `distance_error_m` = head-to-axis distance - goal distance.
inline ApproachCommand approach_command(const ApproachParameters& p, double bearing_rad, double distance_error_m) {
  ApproachCommand out;
  out.facing = std::abs(bearing_rad) < p.facing_tolerance_rad;
  out.command.done = out.facing && std::abs(distance_error_m) < p.distance_tolerance_m;
  if (out.command.done) return out;
  const double forward = std::abs(bearing_rad) < p.drive_within_rad
                             ? std::clamp(p.distance_gain_per_s * distance_error_m, -p.max_speed_m_s, p.max_speed_m_s)
                             : 0.0;
  out.command.velocity = {forward, 0.0,
                          std::clamp(p.turn_gain_per_s * bearing_rad, -p.max_omega_rad_s, p.max_omega_rad_s)};
  return out;
}

// ------------------------------------------------------------------------------ circle

/// Circling the target (the grip direction's movement, section 3.1): sideways around it at the
/// radius it started from, facing it.
struct CircleParameters {
  double arrival_tolerance_rad = core::deg_to_rad(0.5);  ///< done: the remaining angle below this
  double speed_gain_per_s = 1.5;   ///< tangential speed = gain * remaining angle * radius
  double bearing_gain_per_s = 1.5; ///< added turn rate = gain * bearing (keeps facing the target)
  double radius_gain_per_s = 1.0;  ///< radial speed = gain * (radius - starting radius)
  double max_radial_speed_m_s = 0.1;
  double min_turn_radius_m = 0.2;  ///< the turn rate that goes with the speed uses at least this radius
  double max_speed_m_s = 0.25;
  double max_omega_rad_s = 0.6;

  void validate() const {
    core::require_positive("circle.arrival_tolerance_rad", arrival_tolerance_rad);
    core::require_positive("circle.speed_gain_per_s", speed_gain_per_s);
    core::require(bearing_gain_per_s >= 0.0, "circle.bearing_gain_per_s", bearing_gain_per_s, "must not be negative");
    core::require(radius_gain_per_s >= 0.0, "circle.radius_gain_per_s", radius_gain_per_s, "must not be negative");
    core::require_positive("circle.max_radial_speed_m_s", max_radial_speed_m_s);
    core::require_positive("circle.min_turn_radius_m", min_turn_radius_m);
    core::require_positive("circle.max_speed_m_s", max_speed_m_s);
    core::require_positive("circle.max_omega_rad_s", max_omega_rad_s);
  }
};

/// One motion around the target by an action of the grip policy. Moving counter-clockwise
/// around the object (seen from above) by alpha changes the object's pose relative to the base's
/// heading by -alpha; the controller moves so that the pose changes by `action_rad`. Immutable.
class CircleController {
 public:
  /// Starts at odometry yaw `yaw_rad`, the target at `bearing_rad` and horizontal distance
  /// `radius_m` (base centre to the tracked point).
  CircleController(CircleParameters parameters, double action_rad, double yaw_rad, double bearing_rad,
                   double radius_m)
      : parameters_(parameters), angle_(-action_rad), yaw0_(yaw_rad), bearing0_(bearing_rad), radius_(radius_m) {
    parameters_.validate();
    core::require(std::isfinite(action_rad) && std::isfinite(yaw_rad) && std::isfinite(bearing_rad), "action_rad",
                  action_rad, "and the starting yaw and bearing must be finite");
    core::require_positive("radius_m", radius_m);
  }

  /// The angle travelled around the target: the base's turn plus the bearing's change.
  double travelled_rad(double yaw_rad, double bearing_rad) const {
    return core::wrap_pi(yaw_rad - yaw0_) + (bearing_rad - bearing0_);
  }

  /// One frame: odometry yaw, the target's bearing and horizontal distance now.
  BaseCommand step(double yaw_rad, double bearing_rad, double radius_m) const {
    const auto& p = parameters_;
    BaseCommand out;
    const double remaining = angle_ - travelled_rad(yaw_rad, bearing_rad);
    if (std::abs(remaining) < p.arrival_tolerance_rad) {
      out.done = true;
      return out;
    }
    const double speed = std::clamp(p.speed_gain_per_s * remaining * radius_, -p.max_speed_m_s, p.max_speed_m_s);
    // Counter-clockwise around the object: to the right (-y) while turning left.
    const double omega = speed / std::max(p.min_turn_radius_m, radius_) + p.bearing_gain_per_s * bearing_rad;
    out.velocity = {std::clamp(p.radius_gain_per_s * (radius_m - radius_), -p.max_radial_speed_m_s, p.max_radial_speed_m_s),
                    -speed, std::clamp(omega, -p.max_omega_rad_s, p.max_omega_rad_s)};
    return out;
  }

 private:
  CircleParameters parameters_;
  double angle_, yaw0_, bearing0_, radius_;
};

// ------------------------------------------------------------------------------ final approach

/// The final approach: drive until the tracked surface is `grip_surface_x_m` ahead of the base
/// centre and centred on it (the gripper's jaws around the object).
struct FinalApproachParameters {
  double grip_surface_x_m = 0.38;      ///< the tracked surface's x in the base frame when gripping
  double position_tolerance_m = 0.004; ///< done: |x error| and |y| below this
  double forward_gain_per_s = 1.6;
  double max_forward_m_s = 0.2;
  double lateral_gain_per_s = 1.2;
  double max_lateral_m_s = 0.06;
  double heading_gain_per_s = 0.5;     ///< omega = gain * the target's bearing
  double max_omega_rad_s = 0.2;
  double min_range_m = 0.05;           ///< the bearing is taken at no less than this range

  void validate() const {
    core::require_positive("final_approach.grip_surface_x_m", grip_surface_x_m);
    core::require_positive("final_approach.position_tolerance_m", position_tolerance_m);
    core::require_positive("final_approach.forward_gain_per_s", forward_gain_per_s);
    core::require_positive("final_approach.max_forward_m_s", max_forward_m_s);
    core::require_positive("final_approach.lateral_gain_per_s", lateral_gain_per_s);
    core::require_positive("final_approach.max_lateral_m_s", max_lateral_m_s);
    core::require(heading_gain_per_s >= 0.0, "final_approach.heading_gain_per_s", heading_gain_per_s,
                  "must not be negative");
    core::require_positive("final_approach.max_omega_rad_s", max_omega_rad_s);
    core::require_positive("final_approach.min_range_m", min_range_m);
  }
};

/// One frame of the final approach, from the tracked surface point in the base frame.
inline BaseCommand final_approach_command(const FinalApproachParameters& p, const Eigen::Vector3d& surface_in_base) {
  BaseCommand out;
  const double ex = surface_in_base.x() - p.grip_surface_x_m, ey = surface_in_base.y();
  if (std::abs(ex) < p.position_tolerance_m && std::abs(ey) < p.position_tolerance_m) {
    out.done = true;
    return out;
  }
  const double bearing = std::atan2(ey, std::max(p.min_range_m, surface_in_base.x()));
  out.velocity = {std::clamp(p.forward_gain_per_s * ex, -p.max_forward_m_s, p.max_forward_m_s),
                  std::clamp(p.lateral_gain_per_s * ey, -p.max_lateral_m_s, p.max_lateral_m_s),
                  std::clamp(p.heading_gain_per_s * bearing, -p.max_omega_rad_s, p.max_omega_rad_s)};
  return out;
}

// ------------------------------------------------------------------------------ relative move

/// A displacement of the base by odometry (backing off with the object): a straight-line
/// motion that slows down in time to stop at the goal.
struct RelativeMoveParameters {
  double gain_per_s = 2.0;                          ///< speed = gain * remaining distance, at most ...
  double max_speed_m_s = 0.25;
  double deceleration_m_s2 = 0.6;                   ///< ... and at most sqrt(2 * deceleration * distance)
  double max_omega_rad_s = core::deg_to_rad(45.0);
  double angular_deceleration_rad_s2 = core::deg_to_rad(120.0);
  double position_tolerance_m = 0.002;              ///< done: within this of the goal ...
  double yaw_tolerance_rad = core::deg_to_rad(0.2); ///< ... and turned to within this

  void validate() const {
    core::require_positive("relative_move.gain_per_s", gain_per_s);
    core::require_positive("relative_move.max_speed_m_s", max_speed_m_s);
    core::require_positive("relative_move.deceleration_m_s2", deceleration_m_s2);
    core::require_positive("relative_move.max_omega_rad_s", max_omega_rad_s);
    core::require_positive("relative_move.angular_deceleration_rad_s2", angular_deceleration_rad_s2);
    core::require_positive("relative_move.position_tolerance_m", position_tolerance_m);
    core::require_positive("relative_move.yaw_tolerance_rad", yaw_tolerance_rad);
  }
};

/// The odometry pose reached by moving by `displacement` (in the base frame at `from`).
inline hw::Pose2 compose(const hw::Pose2& from, const hw::Pose2& displacement) {
  const double c = std::cos(from.yaw_rad), s = std::sin(from.yaw_rad);
  return {from.x_m + c * displacement.x_m - s * displacement.y_m, from.y_m + s * displacement.x_m + c * displacement.y_m,
          core::wrap_pi(from.yaw_rad + displacement.yaw_rad)};
}

/// A motion by a displacement from a starting odometry pose. Immutable.
class RelativeMove {
 public:
  RelativeMove(RelativeMoveParameters parameters, const hw::Pose2& start, const hw::Pose2& displacement)
      : parameters_(parameters), goal_(compose(start, displacement)) {
    parameters_.validate();
    core::require(start.all_finite() && displacement.all_finite(), "displacement", displacement.x_m,
                  "and the starting pose must be finite");
  }

  const hw::Pose2& goal() const { return goal_; }

  /// One frame, from the odometry pose now.
  BaseCommand step(const hw::Pose2& pose) const {
    const auto& p = parameters_;
    BaseCommand out;
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double gx = goal_.x_m - pose.x_m, gy = goal_.y_m - pose.y_m;
    const double ex = c * gx + s * gy, ey = -s * gx + c * gy;
    const double eyaw = core::wrap_pi(goal_.yaw_rad - pose.yaw_rad);
    const double distance = std::hypot(ex, ey);
    if (distance < p.position_tolerance_m && std::abs(eyaw) < p.yaw_tolerance_rad) {
      out.done = true;
      return out;
    }
    const double speed =
        std::min({p.max_speed_m_s, p.gain_per_s * distance, std::sqrt(2.0 * p.deceleration_m_s2 * distance)});
    const double omega = std::copysign(std::min({p.max_omega_rad_s, p.gain_per_s * std::abs(eyaw),
                                                 std::sqrt(2.0 * p.angular_deceleration_rad_s2 * std::abs(eyaw))}),
                                       eyaw);
    out.velocity = {distance > 0.0 ? speed * ex / distance : 0.0, distance > 0.0 ? speed * ey / distance : 0.0, omega};
    return out;
  }

 private:
  RelativeMoveParameters parameters_;
  hw::Pose2 goal_;
};

}  // namespace activesense::task
