#pragma once
/// \file
/// The simulated robot's devices: implementations of the hw/ interfaces on a sim::World, so that
/// the task code cannot tell the simulation from a robot. Grabbing a camera's frame advances the
/// world to the next frame the task can take (World::frames_per_estimate() periods: the frames
/// that arrive while the task's computer is busy are dropped) when that camera has already
/// delivered the current one, so both cameras of a StereoRig get the frame of the same instant. The world's time is the devices'
/// only clock: they sample on request (hw::read_on_request on World::now()), answering a reading
/// asked at a stamp up to hw::on_request_tolerance in the past with the current one, and a stamp
/// ahead of the world, which only a camera's grab advances, with not_yet after the timeout. For
/// tests, every device can be made to fail with a given status from a chosen moment on.

#include <memory>

#include "activesense/hw/base.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/sim/world.hpp"

namespace activesense::sim {

/// An injected fault: from `after` on, every call returns `status` (ok = no fault).
class FaultInjection {
 public:
  void inject_fault(hw::DeviceStatus status, core::Stamp after = core::Stamp(0)) {
    fault_ = status;
    after_ = after;
  }

 protected:
  hw::DeviceStatus fault(const World& world) const {
    return fault_ != hw::DeviceStatus::ok && world.now() >= after_ ? fault_ : hw::DeviceStatus::ok;
  }

 private:
  hw::DeviceStatus fault_ = hw::DeviceStatus::ok;
  core::Stamp after_;
};

/// One of the two cameras.
class SimCamera final : public hw::Camera, public FaultInjection {
 public:
  SimCamera(World& world, geometry::Side side) : world_(world), side_(side) {}
  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;

 private:
  World& world_;
  geometry::Side side_;
  std::uint64_t delivered_ = ~0ull;
};

/// One of the two zoom lenses.
class SimLens final : public hw::Lens, public FaultInjection {
 public:
  SimLens(World& world, geometry::Side side) : world_(world), side_(side) {}
  const geometry::ZoomLensModel<double>& calibration() const override { return world_.lens_model(side_); }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;
  double max_speed() const override { return world_.parameters().robot.lens_speed_per_s; }

 private:
  World& world_;
  geometry::Side side_;
};

/// The tilt + two-vergence head.
class SimHead final : public hw::Head, public FaultInjection {
 public:
  explicit SimHead(World& world) : world_(world) {}
  const geometry::StereoHead<double>& geometry() const override { return world_.head_model(); }
  hw::DeviceStatus command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                           std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 private:
  World& world_;
};

/// The holonomic base.
class SimBase final : public hw::Base, public FaultInjection {
 public:
  explicit SimBase(World& world) : world_(world) {}
  hw::DeviceStatus command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                 std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus stop() noexcept override;

 private:
  World& world_;
};

/// The lift gripper.
class SimGripper final : public hw::Gripper, public FaultInjection {
 public:
  explicit SimGripper(World& world) : world_(world) {}
  hw::DeviceStatus open(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus close(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lift(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lower(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::GripperState& state, hw::ReadingTime when,
                              std::chrono::nanoseconds timeout) override;

 private:
  hw::DeviceStatus act(World::GripperAction action);
  World& world_;
};

/// The whole simulated robot: a world and every device on it, brought up (configured and
/// activated), plus the stereo rig over the cameras, lenses and head.
class SimRobot {
 public:
  explicit SimRobot(const WorldParameters& parameters);
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  World& world() { return world_; }
  SimCamera& left_camera() { return left_camera_; }
  SimCamera& right_camera() { return right_camera_; }
  SimLens& left_lens() { return left_lens_; }
  SimLens& right_lens() { return right_lens_; }
  SimHead& head() { return head_; }
  SimBase& base() { return base_; }
  SimGripper& gripper() { return gripper_; }
  hw::StereoRig& rig() { return rig_; }

 private:
  World world_;
  SimCamera left_camera_, right_camera_;
  SimLens left_lens_, right_lens_;
  SimHead head_;
  SimBase base_;
  SimGripper gripper_;
  hw::StereoRig rig_;
};

}  // namespace activesense::sim
