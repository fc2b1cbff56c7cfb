#include "activesense/sim/devices.hpp"

#include "activesense/hw/on_request.hpp"

namespace activesense::sim {

using hw::DeviceStatus;

// Every call checks, in order: the lifecycle, an injected fault, the arguments.
#define ACTIVESENSE_SIM_GUARD()                          \
  if (!active()) return DeviceStatus::not_active;        \
  if (const DeviceStatus f = fault(world_); f != DeviceStatus::ok) return f

namespace {

// A reading of the world at `when`, taken by `read` (the world's time is the only clock).
template <typename Read>
DeviceStatus read_world(const World& world, hw::ReadingTime when, std::chrono::nanoseconds timeout, Read read) {
  return hw::read_on_request(when, timeout, hw::on_request_tolerance, [&](std::chrono::nanoseconds) {
    read();
    return DeviceStatus::ok;
  }, [&] { return world.now(); });
}

}  // namespace

DeviceStatus SimCamera::grab(hw::Frame& frame, std::chrono::nanoseconds) {
  ACTIVESENSE_SIM_GUARD();
  // The task's computer was busy for processing_s since the last frame it took: the camera
  // hands it the first frame that arrives once it is done, the ones between are dropped.
  if (delivered_ == world_.frame()) {
    for (int i = 0; i < world_.frames_per_estimate(); ++i) world_.step();
  }
  frame.image = world_.image(side_);
  frame.stamp = world_.now();
  frame.sequence = world_.frame();
  delivered_ = world_.frame();
  return DeviceStatus::ok;
}

DeviceStatus SimLens::command_position(double position, std::chrono::nanoseconds) {
  ACTIVESENSE_SIM_GUARD();
  if (!position_in_range(position)) return DeviceStatus::invalid_argument;
  world_.command_lens(side_, position);
  return DeviceStatus::ok;
}

DeviceStatus SimLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  ACTIVESENSE_SIM_GUARD();
  return read_world(world_, when, timeout, [&] {
    state.position = world_.lens_position(side_);
    state.intrinsics = calibration().intrinsics(state.position);
    state.distortion = calibration().distortion(state.position);
    state.moving = world_.lens_moving(side_);
    state.stamp = world_.now();
  });
}

DeviceStatus SimHead::command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                              std::chrono::nanoseconds) {
  ACTIVESENSE_SIM_GUARD();
  if (!goal_allowed(goal) || !(speeds.tilt_rad_s >= 0.0) || !(speeds.vergence_rad_s >= 0.0)) {
    return DeviceStatus::invalid_argument;
  }
  world_.command_head(goal, speeds);
  return DeviceStatus::ok;
}

DeviceStatus SimHead::read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  ACTIVESENSE_SIM_GUARD();
  return read_world(world_, when, timeout, [&] { state = world_.head_reading(); });
}

DeviceStatus SimBase::command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds) {
  ACTIVESENSE_SIM_GUARD();
  if (!velocity.all_finite()) return DeviceStatus::invalid_argument;
  world_.command_base_velocity(velocity);
  return DeviceStatus::ok;
}


DeviceStatus SimBase::read_odometry(hw::Odometry& odometry, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  ACTIVESENSE_SIM_GUARD();
  return read_world(world_, when, timeout, [&] { odometry = world_.odometry(); });
}

DeviceStatus SimBase::stop() noexcept {
  // A stop always reaches the motors, whatever the lifecycle or an injected fault says.
  world_.stop_base();
  return DeviceStatus::ok;
}

DeviceStatus SimGripper::act(World::GripperAction action) {
  ACTIVESENSE_SIM_GUARD();
  world_.command_gripper(action);
  return DeviceStatus::ok;
}

DeviceStatus SimGripper::open(std::chrono::nanoseconds) { return act(World::GripperAction::open); }
DeviceStatus SimGripper::close(std::chrono::nanoseconds) { return act(World::GripperAction::close); }
DeviceStatus SimGripper::lift(std::chrono::nanoseconds) { return act(World::GripperAction::lift); }
DeviceStatus SimGripper::lower(std::chrono::nanoseconds) { return act(World::GripperAction::lower); }

DeviceStatus SimGripper::read_state(hw::GripperState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  ACTIVESENSE_SIM_GUARD();
  return read_world(world_, when, timeout, [&] { state = world_.gripper_state(); });
}

#undef ACTIVESENSE_SIM_GUARD

SimRobot::SimRobot(const WorldParameters& parameters)
    : world_(parameters), left_camera_(world_, geometry::Side::left), right_camera_(world_, geometry::Side::right),
      left_lens_(world_, geometry::Side::left), right_lens_(world_, geometry::Side::right), head_(world_),
      base_(world_), gripper_(world_),
      rig_(left_camera_, right_camera_, left_lens_, right_lens_, head_, std::chrono::milliseconds(1)) {
  for (hw::Device* device : std::initializer_list<hw::Device*>{&left_camera_, &right_camera_, &left_lens_,
                                                               &right_lens_, &head_, &base_, &gripper_}) {
    hw::bring_up(*device);
  }
}

}  // namespace activesense::sim
