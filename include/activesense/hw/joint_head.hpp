#pragma once
/// \file
/// A hw::Head put together from three joints (section 2.1, Fig. 1: a shared tilt and one
/// vergence axis per camera), each with its own direction and zero, e.g. a PTU's tilt and two
/// Dynamixel servos. The head configuration file (adapters/head) builds one.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "activesense/core/check.hpp"
#include "activesense/core/time.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/joint.hpp"
#include "activesense/hw/on_request.hpp"

namespace activesense::hw {

/// How a head joint angle maps onto its device: head_angle = sign * device_angle + offset_rad.
struct JointMapping {
  double sign = 1.0;  ///< +1 or -1
  double offset_rad = 0.0;

  double to_head(double device_rad) const { return sign * device_rad + offset_rad; }
  double to_device(double head_rad) const { return (head_rad - offset_rad) / sign; }
};

/// The three joints of a head and their mappings.
struct HeadJoints {
  Joint* tilt = nullptr;
  Joint* vergence_left = nullptr;
  Joint* vergence_right = nullptr;
  JointMapping tilt_mapping, vergence_left_mapping, vergence_right_mapping;
};

/// A head on three joints. Goals are checked against the head's limits (geometry()) and, mapped,
/// against each device's limits before anything is sent. The head is moving while any joint is;
/// its stamp is the latest joint reading's. Joints sample on request (a pan-tilt unit, servos)
/// and stamp their readings with the steady clock: read_state() answers ReadingTime::at(s) by
/// hw::read_on_request on that clock, within reading_tolerance. The joints must outlive the head.
class JointHead final : public Head {
 public:
  /// Throws core::InvalidArgument for a missing joint or a sign other than +-1.
  JointHead(geometry::StereoHead<double> geometry, HeadJoints joints)
      : geometry_(std::move(geometry)), joints_(joints) {
    core::require(joints.tilt && joints.vergence_left && joints.vergence_right, "joints", 0,
                  "all three joints must be given");
    for (const JointMapping* mapping :
         {&joints.tilt_mapping, &joints.vergence_left_mapping, &joints.vergence_right_mapping}) {
      core::require(mapping->sign == 1.0 || mapping->sign == -1.0, "sign", mapping->sign, "must be +1 or -1");
      core::require_finite("offset_rad", mapping->offset_rad);
    }
  }

  const geometry::StereoHead<double>& geometry() const override { return geometry_; }

  DeviceStatus command(const geometry::HeadJointState<double>& goal, const HeadSpeeds& speeds,
                       std::chrono::nanoseconds timeout) override {
    if (!active()) return DeviceStatus::not_active;
    if (!goal_allowed(goal) || !std::isfinite(speeds.tilt_rad_s) || !std::isfinite(speeds.vergence_rad_s) ||
        speeds.tilt_rad_s < 0 || speeds.vergence_rad_s < 0) {
      return DeviceStatus::invalid_argument;
    }
    const double tilt = joints_.tilt_mapping.to_device(goal.tilt_rad);
    const double left = joints_.vergence_left_mapping.to_device(goal.vergence_left_rad);
    const double right = joints_.vergence_right_mapping.to_device(goal.vergence_right_rad);
    if (!within(*joints_.tilt, tilt) || !within(*joints_.vergence_left, left) ||
        !within(*joints_.vergence_right, right)) {
      return DeviceStatus::invalid_argument;
    }
    DeviceStatus status = joints_.tilt->command(tilt, speeds.tilt_rad_s, timeout);
    if (status == DeviceStatus::ok) status = joints_.vergence_left->command(left, speeds.vergence_rad_s, timeout);
    if (status == DeviceStatus::ok) status = joints_.vergence_right->command(right, speeds.vergence_rad_s, timeout);
    return status;
  }

  DeviceStatus read_state(HeadState& state, ReadingTime when, std::chrono::nanoseconds timeout) override {
    if (!active()) return DeviceStatus::not_active;
    return read_on_request(when, timeout, reading_tolerance, [&](std::chrono::nanoseconds left_time) {
      JointReading tilt, left, right;
      DeviceStatus status = joints_.tilt->read(tilt, left_time);
      if (status == DeviceStatus::ok) status = joints_.vergence_left->read(left, left_time);
      if (status == DeviceStatus::ok) status = joints_.vergence_right->read(right, left_time);
      if (status != DeviceStatus::ok) return status;
      state.joints.tilt_rad = joints_.tilt_mapping.to_head(tilt.angle_rad);
      state.joints.vergence_left_rad = joints_.vergence_left_mapping.to_head(left.angle_rad);
      state.joints.vergence_right_rad = joints_.vergence_right_mapping.to_head(right.angle_rad);
      if (!state.joints.all_finite()) return DeviceStatus::invalid_reading;
      state.moving = tilt.moving || left.moving || right.moving;
      state.stamp = std::max({tilt.stamp, left.stamp, right.stamp});
      return DeviceStatus::ok;
    });
  }

  /// How far in the past a stamp may lie for read_state() to answer it with the joints' current
  /// readings (hw::read_on_request).
  std::chrono::nanoseconds reading_tolerance = on_request_tolerance;

 protected:
  DeviceStatus on_configure() override {
    for (Joint* joint : {joints_.tilt, joints_.vergence_left, joints_.vergence_right}) {
      const DeviceStatus status = joint->prepare();
      if (status != DeviceStatus::ok) return status;
    }
    return DeviceStatus::ok;
  }
  DeviceStatus on_activate() override { return enable_all(true); }
  DeviceStatus on_deactivate() override { return enable_all(false); }

 private:
  static bool within(const Joint& joint, double device_rad) {
    return device_rad >= joint.min_rad() && device_rad <= joint.max_rad();
  }
  DeviceStatus enable_all(bool enabled) {
    DeviceStatus result = DeviceStatus::ok;
    for (Joint* joint : {joints_.tilt, joints_.vergence_left, joints_.vergence_right}) {
      const DeviceStatus status = joint->set_enabled(enabled);
      if (result == DeviceStatus::ok) result = status;
    }
    return result;
  }

  geometry::StereoHead<double> geometry_;
  HeadJoints joints_;
};

}  // namespace activesense::hw
