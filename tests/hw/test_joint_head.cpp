// hw::JointHead: a head on three joints, their mappings, the limits checked before anything is
// sent, statuses passed through, the lifecycle reaching every joint, the reading contract of a
// device that samples on request.
#include "activesense/hw/joint_head.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "support/device_contract.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

class FakeJoint final : public as::hw::Joint {
 public:
  FakeJoint(double min, double max) : min_(min), max_(max) {}
  DeviceStatus prepare() override { ++prepares; return prepare_status; }
  DeviceStatus set_enabled(bool on) override { enabled = on; return DeviceStatus::ok; }
  DeviceStatus command(double angle_rad, double speed_rad_s, std::chrono::nanoseconds) override {
    ++commands;
    goal = angle_rad;
    speed = speed_rad_s;
    return command_status;
  }
  DeviceStatus read(as::hw::JointReading& reading, std::chrono::nanoseconds) override {
    reading.angle_rad = angle;
    reading.moving = moving;
    reading.stamp = as::core::Stamp(stamp_ns);
    return read_status;
  }
  double min_rad() const override { return min_; }
  double max_rad() const override { return max_; }

  double goal = 0, speed = 0, angle = 0;
  bool moving = false, enabled = false;
  std::int64_t stamp_ns = 0;
  int prepares = 0, commands = 0;
  DeviceStatus prepare_status = DeviceStatus::ok, command_status = DeviceStatus::ok, read_status = DeviceStatus::ok;

 private:
  double min_, max_;
};

struct JointRig {
  FakeJoint tilt{-1.0, 1.0}, left{-0.5, 0.5}, right{-0.5, 0.5};
  as::hw::HeadJoints joints() {
    as::hw::HeadJoints j;
    j.tilt = &tilt;
    j.vergence_left = &left;
    j.vergence_right = &right;
    j.tilt_mapping = {-1.0, 0.1};  // head tilt = -device + 0.1
    j.vergence_right_mapping = {-1.0, 0.0};
    return j;
  }
};

// A head on joints whose readings were taken at the fixture's start, by the steady clock.
class JointHeadFixture final : public as::test::ContractFixture<as::hw::Head> {
 public:
  JointHeadFixture() {
    const auto now = as::core::Stamp::from_steady(std::chrono::steady_clock::now());
    for (FakeJoint* joint : {&rig_.tilt, &rig_.left, &rig_.right}) joint->stamp_ns = now.ns();
    rig_.tilt.angle = -0.2;  // head tilt 0.3
    REQUIRE(head_.configure() == DeviceStatus::ok);
    as::test::expect_on_request_readings<as::hw::Head>(*this, now, 0.3, head_.reading_tolerance);
  }
  as::hw::Head& device() override { return head_; }
  std::optional<as::core::Stamp> non_finite() override {
    rig_.left.angle = std::numeric_limits<double>::quiet_NaN();
    return as::core::Stamp::from_steady(std::chrono::steady_clock::now());
  }

 private:
  JointRig rig_;
  as::hw::JointHead head_{as::geometry::StereoHead<double>(0.3), rig_.joints()};
};

}  // namespace

TEST_CASE("JointHead keeps the reading contract of a device that samples on request", "[hw][joint_head]") {
  JointHeadFixture fixture;
  as::test::check_reading_contract(fixture);
}

TEST_CASE("JointHead maps goals onto its joints and readings back", "[hw][joint_head]") {
  JointRig rig;
  as::hw::JointHead head(as::geometry::StereoHead<double>(0.3), rig.joints());
  CHECK(head.command({}, {}, 10ms) == DeviceStatus::not_active);
  REQUIRE(as::hw::bring_up(head) == DeviceStatus::ok);
  CHECK(rig.tilt.prepares == 1);
  CHECK(rig.right.enabled);

  REQUIRE(head.command({0.3, 0.2, 0.25}, {0.5, 0.7}, 10ms) == DeviceStatus::ok);
  CHECK(rig.tilt.goal == Approx(-0.2));  // (0.3 - 0.1) / -1
  CHECK(rig.tilt.speed == 0.5);
  CHECK(rig.left.goal == Approx(0.2));
  CHECK(rig.right.goal == Approx(-0.25));
  CHECK(rig.right.speed == 0.7);

  rig.tilt.angle = -0.2;
  rig.left.angle = 0.2;
  rig.right.angle = -0.25;
  rig.left.moving = true;
  rig.right.stamp_ns = 42;
  as::hw::HeadState state;
  REQUIRE(head.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK(state.joints.tilt_rad == Approx(0.3));
  CHECK(state.joints.vergence_left_rad == Approx(0.2));
  CHECK(state.joints.vergence_right_rad == Approx(0.25));
  CHECK(state.moving);
  CHECK(state.stamp.ns() == 42);

  CHECK(head.deactivate() == DeviceStatus::ok);
  CHECK_FALSE(rig.tilt.enabled);
}

TEST_CASE("JointHead refuses goals beyond the head's or a device's limits, and non-finite ones", "[hw][joint_head]") {
  JointRig rig;
  as::hw::JointHead head(as::geometry::StereoHead<double>(0.3), rig.joints());
  REQUIRE(as::hw::bring_up(head) == DeviceStatus::ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(head.command({0.0, 0.6, 0.0}, {}, 10ms) == DeviceStatus::invalid_argument);  // the servo's 0.5
  CHECK(head.command({1.2, 0.0, 0.0}, {}, 10ms) == DeviceStatus::invalid_argument);  // device tilt -1.1
  CHECK(head.command({0.0, 0.9, 0.0}, {}, 10ms) == DeviceStatus::invalid_argument);  // the head's 45 deg
  CHECK(head.command({nan, 0.0, 0.0}, {}, 10ms) == DeviceStatus::invalid_argument);
  CHECK(head.command({0.0, 0.0, 0.0}, {nan, 0.0}, 10ms) == DeviceStatus::invalid_argument);
  CHECK(head.command({0.0, 0.0, 0.0}, {-1.0, 0.0}, 10ms) == DeviceStatus::invalid_argument);
  CHECK(rig.tilt.commands + rig.left.commands + rig.right.commands == 0);
}

TEST_CASE("JointHead passes device failures through", "[hw][joint_head]") {
  JointRig rig;
  as::hw::JointHead head(as::geometry::StereoHead<double>(0.3), rig.joints());
  rig.right.prepare_status = DeviceStatus::timeout;
  CHECK(head.configure() == DeviceStatus::timeout);
  CHECK(head.lifecycle_state() == as::hw::LifecycleState::unconfigured);
  rig.right.prepare_status = DeviceStatus::ok;
  REQUIRE(as::hw::bring_up(head) == DeviceStatus::ok);
  rig.left.command_status = DeviceStatus::fault;
  CHECK(head.command({0.0, 0.1, 0.1}, {}, 10ms) == DeviceStatus::fault);
  CHECK(rig.right.commands == 0);
  rig.tilt.read_status = DeviceStatus::timeout;
  as::hw::HeadState state;
  CHECK(head.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::timeout);
  rig.tilt.read_status = DeviceStatus::ok;
  rig.left.angle = std::numeric_limits<double>::infinity();
  CHECK(head.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::invalid_reading);
}

TEST_CASE("JointHead needs three joints and mappings of sign +-1", "[hw][joint_head]") {
  JointRig rig;
  auto joints = rig.joints();
  joints.vergence_left = nullptr;
  CHECK_THROWS_AS(as::hw::JointHead(as::geometry::StereoHead<double>(0.3), joints), as::core::InvalidArgument);
  joints = rig.joints();
  joints.tilt_mapping.sign = 0.0;
  CHECK_THROWS_AS(as::hw::JointHead(as::geometry::StereoHead<double>(0.3), joints), as::core::InvalidArgument);
  joints = rig.joints();
  joints.vergence_right_mapping.offset_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(as::hw::JointHead(as::geometry::StereoHead<double>(0.3), joints), as::core::InvalidArgument);
}
