#pragma once
// The reading contract of the device interfaces (hw/reading_time.hpp), one set of checks that
// every implementation of hw::Head, hw::Lens, hw::Gripper and hw::Base passes: a fixture gives
// the device readings over a span of time and says what it must answer; check_reading_contract()
// asks for them.

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "activesense/hw/base.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"

namespace activesense::test {

// One read of any device interface, and a number of its reading that the fixtures vary.
template <typename Device, typename Reading>
hw::DeviceStatus read_reading(Device& device, Reading& reading, hw::ReadingTime when,
                              std::chrono::nanoseconds timeout) {
  return device.read_state(reading, when, timeout);
}
inline hw::DeviceStatus read_reading(hw::Base& device, hw::Odometry& reading, hw::ReadingTime when,
                                     std::chrono::nanoseconds timeout) {
  return device.read_odometry(reading, when, timeout);
}
inline double key_of(const hw::HeadState& reading) { return reading.joints.tilt_rad; }
inline double key_of(const hw::LensState& reading) { return reading.position; }
inline double key_of(const hw::GripperState& reading) { return reading.lifted ? 1.0 : 0.0; }
inline double key_of(const hw::Odometry& reading) { return reading.pose.x_m; }

// The reading type of each device interface.
template <typename Device>
struct ReadingOf;
template <>
struct ReadingOf<hw::Head> { using type = hw::HeadState; };
template <>
struct ReadingOf<hw::Lens> { using type = hw::LensState; };
template <>
struct ReadingOf<hw::Gripper> { using type = hw::GripperState; };
template <>
struct ReadingOf<hw::Base> { using type = hw::Odometry; };

// A device under test with its readings, and what it must answer. The device is configured but
// not active; the fixture owns whatever the device needs (a world, a run, a ROS graph's topics).
template <typename Device>
struct ContractFixture {
  ContractFixture() = default;
  ContractFixture(const ContractFixture&) = delete;
  ContractFixture& operator=(const ContractFixture&) = delete;
  virtual ~ContractFixture() = default;

  virtual Device& device() = 0;
  // Gives the device a non-finite reading, or names one it has, and returns its stamp; none for
  // a device that cannot be given one (the fixture says why).
  virtual std::optional<core::Stamp> non_finite() { return std::nullopt; }

  core::Stamp latest;             // latest() answers a reading taken at or after this
  double latest_key = 0.0;        // with this key_of()
  core::Stamp held;               // a past stamp the device still answers
  double held_key = 0.0;          // with this key_of()
  core::Duration near{0};         // the answer to `held` is stamped within this of it
  double key_tolerance = 1e-9;    // how closely key_of() must agree
  core::Stamp too_old;            // older than any reading the device keeps
  core::Stamp ahead;              // later than any reading that will come
  bool waits = true;              // waits the timeout for `ahead`; a recording answers at once
  // What a read at the non-finite reading's stamp returns.
  hw::DeviceStatus non_finite_status = hw::DeviceStatus::invalid_reading;
};

// What a device that samples on request (hw::read_on_request) answers, its clock at `now`, its
// current reading's key_of() `key`: that reading for latest() and for a stamp up to `tolerance`
// old, too_old before, and not_yet after the timeout for a stamp its clock does not reach.
template <typename Device>
void expect_on_request_readings(ContractFixture<Device>& fixture, core::Stamp now, double key,
                                std::chrono::nanoseconds tolerance) {
  using namespace std::chrono_literals;
  fixture.latest = now;
  fixture.latest_key = fixture.held_key = key;
  fixture.held = now - 50ms;
  fixture.near = tolerance;
  fixture.too_old = now - tolerance - 100ms;
  fixture.ahead = now + 10s;
  fixture.waits = true;
}

// Asks `fixture`'s device for its readings and checks the answers: not_active before activation;
// latest() ok; a past stamp within its history answered with the reading of that time; a stamp
// older than its history too_old; a future stamp with nothing coming not_yet after about the
// timeout (not much longer; at once for a recording); a non-finite reading rejected.
template <typename Device>
void check_reading_contract(ContractFixture<Device>& fixture) {
  using namespace std::chrono_literals;
  using Reading = typename ReadingOf<Device>::type;
  using Clock = std::chrono::steady_clock;
  Device& device = fixture.device();
  Reading reading;
  const auto latest = hw::ReadingTime::latest();
  const auto at = [](core::Stamp stamp) { return hw::ReadingTime::at(stamp); };

  CHECK(read_reading(device, reading, latest, 10ms) == hw::DeviceStatus::not_active);
  CHECK(read_reading(device, reading, at(fixture.held), 10ms) == hw::DeviceStatus::not_active);
  REQUIRE(device.activate() == hw::DeviceStatus::ok);

  {
    INFO("latest()");
    REQUIRE(read_reading(device, reading, latest, 2s) == hw::DeviceStatus::ok);
    CHECK(reading.stamp >= fixture.latest);
    CHECK(key_of(reading) == Approx(fixture.latest_key).margin(fixture.key_tolerance));
  }
  {
    INFO("at a past stamp within the history");
    REQUIRE(read_reading(device, reading, at(fixture.held), 2s) == hw::DeviceStatus::ok);
    CHECK(std::abs((reading.stamp - fixture.held).count()) <= fixture.near.count());
    CHECK(key_of(reading) == Approx(fixture.held_key).margin(fixture.key_tolerance));
  }
  {
    INFO("at a stamp older than the history");
    const Reading before = reading;
    CHECK(read_reading(device, reading, at(fixture.too_old), 2s) == hw::DeviceStatus::too_old);
    CHECK(reading.stamp == before.stamp);
  }
  {
    INFO("at a future stamp with nothing arriving");
    const auto timeout = 150ms;
    const auto start = Clock::now();
    CHECK(read_reading(device, reading, at(fixture.ahead), timeout) == hw::DeviceStatus::not_yet);
    const auto elapsed = Clock::now() - start;
    if (fixture.waits) CHECK(elapsed >= timeout);
    CHECK(elapsed < timeout + 100ms);
  }
  if (const auto stamp = fixture.non_finite()) {
    INFO("a non-finite reading");
    CHECK(read_reading(device, reading, at(*stamp), 300ms) == fixture.non_finite_status);
  }
}

}  // namespace activesense::test
