#pragma once
/// \file
/// One axis of a FLIR pan-tilt unit as a hw::Joint, to build the paper's head (section 2.1)
/// with hw::JointHead: usually the tilt joint, with the vergence joints on servos.

#include "activesense/hw/joint.hpp"
#include "activesense/ptu/ptu_protocol.hpp"

namespace activesense::ptu {

/// A PTU axis. prepare() initialises the unit once for both of its axes (again after a fault).
/// The axis counts as moving while its position differs from the last goal by more than
/// `settled_steps`. The protocol must outlive the joint.
class PtuJoint final : public hw::Joint {
 public:
  PtuJoint(PtuProtocol& unit, PtuAxis axis, long settled_steps = 1)
      : unit_(unit), axis_(axis), settled_steps_(settled_steps) {}

  hw::DeviceStatus prepare() override;
  hw::DeviceStatus set_enabled(bool) override { return hw::DeviceStatus::ok; }
  hw::DeviceStatus command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read(hw::JointReading& reading, std::chrono::nanoseconds timeout) override;
  double min_rad() const override { return unit_.axis(axis_).min_rad(); }
  double max_rad() const override { return unit_.axis(axis_).max_rad(); }

 private:
  PtuProtocol& unit_;
  PtuAxis axis_;
  long settled_steps_;
  long goal_steps_ = 0;
  bool has_goal_ = false;
  double speed_rad_s_ = -1.0;  ///< the speed last sent (-1: none)
};

}  // namespace activesense::ptu
