#pragma once
/// \file
/// Kinematics of the paper's stereo head (section 2.1, Fig. 1): a shared tilt axis and one
/// vergence axis per camera (the pan axis is unused), a baseline between the vergence axes, and
/// a fixed mounting transform of each camera on its vergence axis.
///
/// Frames (REP 103). The head frame has x forward, y left, z up, its origin on the tilt axis
/// midway between the vergence axes. Tilt rotates about the head's y axis: positive tilt looks
/// down. Each vergence axis is the tilted frame's z axis through (0, +-baseline/2, 0) (left
/// camera at +y); a vergence angle is a rotation about it, positive counter-clockwise seen from
/// above (toward the left), so converging on a point ahead gives a negative left and a positive
/// right vergence. On each vergence link the camera's optical frame (z forward, x right, y down)
/// looks along the link's x axis, after the optional mounting transform.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/geometry/stereo_cameras.hpp"

namespace activesense::geometry {

/// The head's joint angles at one instant, radians.
template <typename Scalar>
struct HeadJointState {
  Scalar tilt_rad = Scalar(0);
  Scalar vergence_left_rad = Scalar(0);
  Scalar vergence_right_rad = Scalar(0);

  bool all_finite() const {
    return std::isfinite(tilt_rad) && std::isfinite(vergence_left_rad) && std::isfinite(vergence_right_rad);
  }
};

/// Joint limits, radians (inclusive).
template <typename Scalar>
struct HeadJointLimits {
  Scalar tilt_min_rad = core::deg_to_rad(Scalar(-60));
  Scalar tilt_max_rad = core::deg_to_rad(Scalar(60));
  Scalar vergence_min_rad = core::deg_to_rad(Scalar(-45));
  Scalar vergence_max_rad = core::deg_to_rad(Scalar(45));

  bool contains(const HeadJointState<Scalar>& q) const {
    return q.tilt_rad >= tilt_min_rad && q.tilt_rad <= tilt_max_rad &&
           q.vergence_left_rad >= vergence_min_rad && q.vergence_left_rad <= vergence_max_rad &&
           q.vergence_right_rad >= vergence_min_rad && q.vergence_right_rad <= vergence_max_rad;
  }
};

/// The outcome of a fixation request.
enum class FixationStatus {
  ok,
  not_finite,       ///< the point was not finite
  not_in_front,     ///< the point is too close to, or behind, the vergence axes
  outside_limits,   ///< the angles exist but violate the joint limits (they are still returned)
};

/// Joint angles that put a point on both optical axes, i.e. at both principal points.
template <typename Scalar>
struct Fixation {
  HeadJointState<Scalar> joints;
  FixationStatus status = FixationStatus::not_finite;

  bool ok() const { return status == FixationStatus::ok; }
};

/// The geometry of a tilt + two-vergence stereo head. Immutable after construction; safe to
/// share between threads.
template <typename Scalar>
class StereoHead {
 public:
  using Isometry = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  /// `baseline_m`: distance between the vergence axes. `mount_left`, `mount_right`: pose of
  /// each camera's optical-frame-aligned link on its vergence link (identity for an ideal head:
  /// the optical centre on the vergence axis, looking along the link's x axis). Throws
  /// core::InvalidArgument for a non-positive baseline, inverted limits or non-finite mounts.
  explicit StereoHead(Scalar baseline_m, HeadJointLimits<Scalar> limits = {},
                      const Isometry& mount_left = Isometry::Identity(),
                      const Isometry& mount_right = Isometry::Identity())
      : baseline_m_(baseline_m), limits_(limits), mount_{mount_left, mount_right} {
    core::require_positive("baseline_m", baseline_m);
    core::require(limits.tilt_min_rad < limits.tilt_max_rad, "tilt_min_rad", limits.tilt_min_rad,
                  "must be below tilt_max_rad");
    core::require(limits.vergence_min_rad < limits.vergence_max_rad, "vergence_min_rad",
                  limits.vergence_min_rad, "must be below vergence_max_rad");
    core::require_all_finite("mount_left", mount_left.matrix());
    core::require_all_finite("mount_right", mount_right.matrix());
  }

  Scalar baseline_m() const { return baseline_m_; }
  const HeadJointLimits<Scalar>& limits() const { return limits_; }
  /// The mounting transform of one camera on its vergence link.
  const Isometry& mount(Side side) const { return mount_[side == Side::left ? 0 : 1]; }

  /// The pose of one camera's optical frame in the head frame at the given joint angles.
  Isometry head_from_camera(Side side, const HeadJointState<Scalar>& q) const {
    const bool left = side == Side::left;
    const Scalar vergence = left ? q.vergence_left_rad : q.vergence_right_rad;
    Isometry tilt = Isometry::Identity();
    tilt.linear() = Eigen::AngleAxis<Scalar>(q.tilt_rad, Vec3::UnitY()).toRotationMatrix();
    Isometry axis = Isometry::Identity();
    axis.translation() = Vec3(Scalar(0), (left ? Scalar(0.5) : Scalar(-0.5)) * baseline_m_, Scalar(0));
    axis.linear() = Eigen::AngleAxis<Scalar>(vergence, Vec3::UnitZ()).toRotationMatrix();
    return tilt * axis * mount_[left ? 0 : 1] * link_from_optical();
  }

  /// Both cameras at the given joint angles, with the intrinsics in force.
  StereoCameras<Scalar> cameras(const HeadJointState<Scalar>& q, const PinholeIntrinsics<Scalar>& left,
                                const PinholeIntrinsics<Scalar>& right) const {
    return {{head_from_camera(Side::left, q), left}, {head_from_camera(Side::right, q), right}};
  }

  /// The tilt and vergences that put `point` (head frame) on both optical axes, in closed
  /// form for an ideal head (identity mounts). With calibrated mounts the result is refined by
  /// Gauss-Newton on the normalised image coordinates of both cameras; a shared tilt cannot
  /// always satisfy both cameras exactly, and the least-squares angles are returned.
  Fixation<Scalar> fixate(const Vec3& point) const {
    Fixation<Scalar> result;
    if (!point.allFinite()) return result;
    // Closed form: tilt brings the point into the tilted frame's x-y plane, ahead.
    const Scalar range_xz = std::hypot(point.x(), point.z());
    if (!(range_xz > Scalar(1e-9))) {
      result.status = FixationStatus::not_in_front;
      return result;
    }
    HeadJointState<Scalar> q;
    q.tilt_rad = std::atan2(-point.z(), point.x());
    const Vec3 p_tilt = Eigen::AngleAxis<Scalar>(-q.tilt_rad, Vec3::UnitY()) * point;
    const Scalar half = baseline_m_ / Scalar(2);
    q.vergence_left_rad = std::atan2(p_tilt.y() - half, p_tilt.x());
    q.vergence_right_rad = std::atan2(p_tilt.y() + half, p_tilt.x());
    if (!mounts_are_identity()) refine_fixation(point, q);
    if (!(optical_depth(Side::left, q, point) > Scalar(0)) || !(optical_depth(Side::right, q, point) > Scalar(0))) {
      result.status = FixationStatus::not_in_front;
      return result;
    }
    result.joints = q;
    result.status = limits_.contains(q) ? FixationStatus::ok : FixationStatus::outside_limits;
    return result;
  }

 private:
  // The optical frame (z forward, x right, y down) in a link frame (x forward, y left, z up).
  static Isometry link_from_optical() {
    Isometry t = Isometry::Identity();
    t.linear() << Scalar(0), Scalar(0), Scalar(1), Scalar(-1), Scalar(0), Scalar(0), Scalar(0),
        Scalar(-1), Scalar(0);
    return t;
  }

  bool mounts_are_identity() const {
    const auto identity = Isometry::Identity().matrix();
    return mount_[0].matrix() == identity && mount_[1].matrix() == identity;
  }

  Vec3 in_camera(Side side, const HeadJointState<Scalar>& q, const Vec3& point) const {
    return head_from_camera(side, q).inverse(Eigen::Isometry) * point;
  }

  Scalar optical_depth(Side side, const HeadJointState<Scalar>& q, const Vec3& point) const {
    return in_camera(side, q, point).z();
  }

  // Gauss-Newton on r(q) = (x/z, y/z) of both cameras, with a numerical Jacobian (3 joints).
  void refine_fixation(const Vec3& point, HeadJointState<Scalar>& q) const {
    const auto residual = [&](const HeadJointState<Scalar>& s) {
      const Vec3 l = in_camera(Side::left, s, point), r = in_camera(Side::right, s, point);
      Eigen::Matrix<Scalar, 4, 1> e;
      e << l.x() / l.z(), l.y() / l.z(), r.x() / r.z(), r.y() / r.z();
      return e;
    };
    const Scalar h = std::sqrt(std::numeric_limits<Scalar>::epsilon());
    for (int iteration = 0; iteration < 20; ++iteration) {
      const Eigen::Matrix<Scalar, 4, 1> e = residual(q);
      Eigen::Matrix<Scalar, 4, 3> j;
      for (int k = 0; k < 3; ++k) {
        HeadJointState<Scalar> plus = q, minus = q;
        Scalar* const plus_joint[3] = {&plus.tilt_rad, &plus.vergence_left_rad, &plus.vergence_right_rad};
        Scalar* const minus_joint[3] = {&minus.tilt_rad, &minus.vergence_left_rad, &minus.vergence_right_rad};
        *plus_joint[k] += h;
        *minus_joint[k] -= h;
        j.col(k) = (residual(plus) - residual(minus)) / (Scalar(2) * h);
      }
      const Eigen::Matrix<Scalar, 3, 1> step = (j.transpose() * j).ldlt().solve(-j.transpose() * e);
      if (!step.allFinite()) return;
      q.tilt_rad += step(0);
      q.vergence_left_rad += step(1);
      q.vergence_right_rad += step(2);
      // 1e-12 rad in double; in float, whose angles are resolved to about 1e-7, 16 epsilon.
      if (step.norm() < std::max(Scalar(1e-12), Scalar(16) * std::numeric_limits<Scalar>::epsilon())) return;
    }
  }

  Scalar baseline_m_;
  HeadJointLimits<Scalar> limits_;
  Isometry mount_[2];
};

using StereoHeadd = StereoHead<double>;
using StereoHeadf = StereoHead<float>;

}  // namespace activesense::geometry
