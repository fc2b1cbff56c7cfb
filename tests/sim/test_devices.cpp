// The simulated devices behind the hw/ interfaces: frame sequencing, statuses, faults, and the
// reading contract with the world's time as the only clock.
#include <catch2/catch.hpp>

#include <limits>

#include "activesense/sim/devices.hpp"
#include "support/sim_contract.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

TEST_CASE("sim devices: both cameras of the rig deliver the same instant, one frame period apart") {
  as::sim::SimRobot robot({});
  as::hw::StereoFrame a, b;
  REQUIRE(robot.rig().grab(a, 100ms) == DeviceStatus::ok);
  REQUIRE(robot.rig().grab(b, 100ms) == DeviceStatus::ok);
  CHECK((b.stamp - a.stamp) == std::chrono::milliseconds(40));
  CHECK(b.sequence == a.sequence + 1);
  CHECK(a.left.size() == cv::Size(640, 480));
  CHECK(a.right.size() == cv::Size(640, 480));
  // A frame handed out stays valid after the next one is rendered.
  CHECK(cv::norm(a.left, b.left, cv::NORM_INF) > 0.0);
}

TEST_CASE("sim devices: lens and head readings follow the commands") {
  as::sim::SimRobot robot({});
  REQUIRE(robot.left_lens().command_focal_length(1000.0, 10ms) == DeviceStatus::ok);
  REQUIRE(robot.head().command({0.1, -0.05, 0.05}, {}, 10ms) == DeviceStatus::ok);
  as::hw::StereoFrame frame;
  for (int i = 0; i < 60; ++i) REQUIRE(robot.rig().grab(frame, 100ms) == DeviceStatus::ok);
  CHECK(frame.left_lens.intrinsics.fx == Approx(1000.0).epsilon(1e-9));
  CHECK_FALSE(frame.left_lens.moving);
  CHECK(frame.joints.tilt_rad == Approx(0.1).margin(0.002));
  CHECK(robot.head().command({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, {}, 10ms) ==
        DeviceStatus::invalid_argument);
  CHECK(robot.left_lens().command_position(-5.0, 10ms) == DeviceStatus::invalid_argument);
}

TEST_CASE("sim devices: an injected fault reaches the caller, stop() still works") {
  as::sim::SimRobot robot({});
  as::hw::StereoFrame frame;
  REQUIRE(robot.base().command_velocity({0.2, 0.0, 0.0}, 10ms) == DeviceStatus::ok);
  robot.base().inject_fault(DeviceStatus::fault);
  robot.right_camera().inject_fault(DeviceStatus::timeout, as::core::Stamp(200'000'000));
  int ok = 0;
  DeviceStatus status = DeviceStatus::ok;
  while ((status = robot.rig().grab(frame, 100ms)) == DeviceStatus::ok) ++ok;
  CHECK(status == DeviceStatus::timeout);
  CHECK(ok == 5);
  as::hw::Odometry odometry;
  CHECK(robot.base().read_odometry(odometry, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::fault);
  CHECK(robot.base().stop() == DeviceStatus::ok);
  CHECK(robot.world().odometry().velocity.vx_m_s == 0.0);
  robot.base().inject_fault(DeviceStatus::ok);
  CHECK(robot.base().deactivate() == DeviceStatus::ok);
  CHECK(robot.base().command_velocity({0.1, 0.0, 0.0}, 10ms) == DeviceStatus::not_active);
  CHECK(robot.base().stop() == DeviceStatus::ok);
}

TEST_CASE("sim devices: the gripper reports busy until its motion is done") {
  as::sim::SimRobot robot({});
  as::hw::GripperState state;
  REQUIRE(robot.gripper().close(10ms) == DeviceStatus::ok);
  REQUIRE(robot.gripper().read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK(state.busy);
  as::hw::Frame frame;
  for (int i = 0; i < 20; ++i) robot.left_camera().grab(frame, 10ms);
  REQUIRE(robot.gripper().read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK_FALSE(state.busy);
  CHECK(state.closed);
  CHECK_FALSE(state.holding);  // nothing in the jaws at the start pose
  CHECK(std::isnan(state.grip_position_m));
}

namespace {

// A second device of a kind on a moving robot's world, configured, not active: the one the
// contract checks; the robot's own device of that kind tells the current reading.
template <typename Interface, typename Concrete>
class SimFixture final : public as::test::MovingRobot, public as::test::ContractFixture<Interface> {
 public:
  template <typename Probe, typename... Args>
  explicit SimFixture(Probe probe, Args... args) : device_(robot.world(), args...) {
    REQUIRE(device_.configure() == DeviceStatus::ok);
    as::test::expect_world_readings<Interface>(*this, probe(robot), robot.world());
  }
  Interface& device() override { return device_; }

 private:
  Concrete device_;
};

}  // namespace

TEST_CASE("sim devices: the reading contract, the world's time the only clock") {
  using as::sim::SimRobot;
  SECTION("head") {
    SimFixture<as::hw::Head, as::sim::SimHead> fixture([](SimRobot& r) -> as::hw::Head& { return r.head(); });
    as::test::check_reading_contract(fixture);
  }
  SECTION("lens") {
    SimFixture<as::hw::Lens, as::sim::SimLens> fixture([](SimRobot& r) -> as::hw::Lens& { return r.left_lens(); },
                                                       as::geometry::Side::left);
    as::test::check_reading_contract(fixture);
  }
  SECTION("gripper") {
    SimFixture<as::hw::Gripper, as::sim::SimGripper> fixture(
        [](SimRobot& r) -> as::hw::Gripper& { return r.gripper(); });
    as::test::check_reading_contract(fixture);
  }
  SECTION("base") {
    SimFixture<as::hw::Base, as::sim::SimBase> fixture([](SimRobot& r) -> as::hw::Base& { return r.base(); });
    as::test::check_reading_contract(fixture);
  }
}
