#pragma once
// The reading contract (support/device_contract.hpp) on the simulated robot: a robot in motion
// (head, lens, base and gripper commanded, the world run for half a second) and what a device
// that reads the world on request must answer, the world's time being its only clock.

#include "activesense/hw/on_request.hpp"
#include "activesense/sim/devices.hpp"
#include "support/device_contract.hpp"

namespace activesense::test {

// A simulated robot whose devices have moved for half a second.
struct MovingRobot {
  sim::SimRobot robot{sim::WorldParameters{}};
  MovingRobot() {
    using namespace std::chrono_literals;
    REQUIRE(robot.head().command({0.1, -0.05, 0.05}, {}, 10ms) == hw::DeviceStatus::ok);
    REQUIRE(robot.left_lens().command_position(600.0, 10ms) == hw::DeviceStatus::ok);
    REQUIRE(robot.base().command_velocity({0.1, 0.0, 0.0}, 10ms) == hw::DeviceStatus::ok);
    REQUIRE(robot.gripper().lift(10ms) == hw::DeviceStatus::ok);
    hw::Frame frame;
    for (int i = 0; i < 12; ++i) REQUIRE(robot.left_camera().grab(frame, 10ms) == hw::DeviceStatus::ok);
  }
};

// What a device reading `world` on request answers (expect_on_request_readings() by the world's
// clock, which only a camera's grab advances), `probe` (an active device of the same kind on that
// world) telling its current reading. No non-finite reading: the world computes its readings,
// and refuses non-finite commands.
template <typename Device>
void expect_world_readings(ContractFixture<Device>& fixture, Device& probe, const sim::World& world) {
  typename ReadingOf<Device>::type reading;
  REQUIRE(read_reading(probe, reading, hw::ReadingTime::latest(), std::chrono::nanoseconds(0)) ==
          hw::DeviceStatus::ok);
  expect_on_request_readings(fixture, world.now(), key_of(reading), hw::on_request_tolerance);
  fixture.key_tolerance = 1e-3;  // the head's encoder noise: 0.02 degrees
}

}  // namespace activesense::test
