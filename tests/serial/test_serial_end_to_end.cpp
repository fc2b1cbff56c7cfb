// End to end over pseudo-terminals: the adapters' real termios code path against simulated
// devices (tests/support/fake_ptu.hpp, fake_dynamixel.hpp) serving the master side.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <thread>

#include "activesense/dynamixel/servo_joint.hpp"
#include "activesense/hw/joint_head.hpp"
#include "activesense/ptu/ptu_joint.hpp"
#include "activesense/serial/serial_port.hpp"
#include "support/fake_dynamixel.hpp"
#include "support/fake_ptu.hpp"
#include "support/pseudo_terminal.hpp"

using activesense::hw::DeviceStatus;
namespace serial = activesense::serial;
namespace x = activesense::dynamixel::xseries;
using namespace std::chrono_literals;

TEST_CASE("Serial port: missing devices, non-terminals and unsupported rates fail clearly", "[serial]") {
  serial::SerialPort missing({"/dev/activesense-no-such-port", 57600});
  CHECK(missing.open() == DeviceStatus::fault);
  CHECK(missing.last_error().find("cannot open") != std::string::npos);
  CHECK_FALSE(missing.is_open());
  std::uint8_t byte = 0;
  std::size_t received = 0;
  CHECK(missing.read_some(&byte, 1, received, 1ms) == DeviceStatus::fault);
  CHECK(missing.write(&byte, 1, 1ms) == DeviceStatus::fault);

  serial::SerialPort not_a_tty({"/dev/null", 57600});
  CHECK(not_a_tty.open() == DeviceStatus::fault);
  CHECK(not_a_tty.last_error().find("not a serial port") != std::string::npos);

  serial::SerialPort odd_rate({"/dev/null", 12345});
  CHECK(odd_rate.open() == DeviceStatus::fault);
  CHECK(odd_rate.last_error().find("baud rate 12345") != std::string::npos);
  CHECK(serial::supported_baud_rate(1000000));
  CHECK_FALSE(serial::supported_baud_rate(0));
}

TEST_CASE("Serial port over a pseudo-terminal: bytes both ways, timeouts, reopen", "[serial]") {
  activesense::test::PseudoTerminal pty([](const std::vector<std::uint8_t>& in) {
    std::vector<std::uint8_t> out(in.rbegin(), in.rend());  // answers reversed
    return out;
  });
  serial::SerialPort port({pty.path(), 115200});
  REQUIRE(port.open() == DeviceStatus::ok);
  const std::uint8_t hello[] = {'a', 'b', 'c', 0x00, 0xFF, '\n', '\r', 0x11, 0x13};  // raw: no translation
  REQUIRE(port.write(hello, sizeof hello, 100ms) == DeviceStatus::ok);
  std::vector<std::uint8_t> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (got.size() < sizeof hello && std::chrono::steady_clock::now() < deadline) {
    std::uint8_t buffer[64];
    std::size_t received = 0;
    if (port.read_some(buffer, sizeof buffer, received, 100ms) == DeviceStatus::ok) {
      got.insert(got.end(), buffer, buffer + received);
    }
  }
  CHECK(got == std::vector<std::uint8_t>(std::rbegin(hello), std::rend(hello)));
  std::uint8_t byte = 0;
  std::size_t received = 0;
  const auto before = std::chrono::steady_clock::now();
  CHECK(port.read_some(&byte, 1, received, 30ms) == DeviceStatus::timeout);
  CHECK(std::chrono::steady_clock::now() - before >= 25ms);
  port.close();
  CHECK(port.open() == DeviceStatus::ok);
}

TEST_CASE("Head on a PTU's tilt and two Dynamixel vergence servos, over pseudo-terminals", "[serial]") {
  activesense::test::FakePtu ptu_device;
  activesense::test::FakeDynamixelBus servo_bus({1, 2});
  activesense::test::PseudoTerminal ptu_line([&](const std::vector<std::uint8_t>& in) { return ptu_device(in); });
  activesense::test::PseudoTerminal servo_line([&](const std::vector<std::uint8_t>& in) { return servo_bus(in); });

  serial::SerialPort ptu_port({ptu_line.path(), 9600});
  serial::SerialPort servo_port({servo_line.path(), 1000000});
  activesense::ptu::PtuProtocol ptu(ptu_port);
  activesense::dynamixel::DynamixelBus bus(servo_port);
  activesense::ptu::PtuJoint tilt(ptu, activesense::ptu::PtuAxis::tilt);
  activesense::dynamixel::ServoJoint left(bus, 1), right(bus, 2);
  activesense::hw::HeadJoints joints;
  joints.tilt = &tilt;
  joints.vergence_left = &left;
  joints.vergence_right = &right;
  joints.vergence_right_mapping.sign = -1.0;  // the right servo is mounted mirrored
  activesense::hw::JointHead head(activesense::geometry::StereoHead<double>(0.3), joints);

  REQUIRE(activesense::hw::bring_up(head) == DeviceStatus::ok);
  CHECK(servo_bus.value(1, x::torque_enable) == 1);
  CHECK(servo_bus.value(2, x::torque_enable) == 1);
  CHECK(tilt.min_rad() == Approx(-3630 * 46.2857 * 3.14159265358979 / 648000));

  activesense::geometry::HeadJointState<double> goal;
  goal.tilt_rad = -0.2;
  goal.vergence_left_rad = 0.1;
  goal.vergence_right_rad = -0.15;
  REQUIRE(head.command(goal, {0.8, 1.0}, 100ms) == DeviceStatus::ok);
  activesense::hw::HeadState state;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  bool moved = false;
  do {
    REQUIRE(head.read_state(state, activesense::hw::ReadingTime::latest(), 100ms) == DeviceStatus::ok);
    moved = moved || state.moving;
    std::this_thread::sleep_for(10ms);
  } while (state.moving && std::chrono::steady_clock::now() < deadline);
  CHECK(moved);
  CHECK_FALSE(state.moving);
  // "Not moving" is within a step of the goal (PtuJoint's settled_steps): wait for the unit's
  // own end of motion ("A") before reading the final position.
  REQUIRE(ptu.await(2s) == DeviceStatus::ok);
  REQUIRE(head.read_state(state, activesense::hw::ReadingTime::latest(), 100ms) == DeviceStatus::ok);
  const double tilt_step = 46.2857 * 3.14159265358979 / 648000;
  const double servo_step = 2 * 3.14159265358979 / 4096;
  CHECK(std::fabs(state.joints.tilt_rad - goal.tilt_rad) <= tilt_step);
  CHECK(std::fabs(state.joints.vergence_left_rad - goal.vergence_left_rad) <= servo_step);
  CHECK(std::fabs(state.joints.vergence_right_rad - goal.vergence_right_rad) <= servo_step);
  // The mirrored servo turned the other way: +0.15 rad on the device.
  CHECK(double(servo_bus.value(2, x::goal_position)) == Approx(2048 + 0.15 / servo_step).margin(0.5));
  const auto sent = ptu_device.commands();
  CHECK(std::find(sent.begin(), sent.end(), "TP" + std::to_string(std::lround(-0.2 / tilt_step))) != sent.end());

  // Beyond the head's limits, or beyond a device's: refused, nothing moves.
  goal.vergence_left_rad = 2.0;
  CHECK(head.command(goal, {}, 100ms) == DeviceStatus::invalid_argument);
  CHECK(head.deactivate() == DeviceStatus::ok);
  CHECK(servo_bus.value(1, x::torque_enable) == 0);
}
