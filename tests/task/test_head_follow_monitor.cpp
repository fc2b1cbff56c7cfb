// The head watched against its commands: a joint standing off its goal for stall_s is stuck; a
// joint on its way, at its goal, or with noisy readings is not.
#include <catch2/catch.hpp>

#include <random>

#include "activesense/task/head_follow_monitor.hpp"

namespace as = activesense;
using as::task::HeadJoint;
using Joints = as::geometry::HeadJointState<double>;
using namespace std::chrono_literals;

namespace {

const double one_deg = as::core::deg_to_rad(1.0);

// Frames every 40 ms from t = 0: the first frame at which the monitor names a joint, and which.
template <typename Reading>
std::optional<std::pair<int, HeadJoint>> first_stuck(as::task::HeadFollowMonitor& monitor, const Joints& goal,
                                                     Reading reading, int frames) {
  monitor.commanded(goal);
  for (int i = 0; i < frames; ++i) {
    const auto stamp = as::core::Stamp::from_seconds(0.04 * i);
    if (const auto joint = monitor.update(reading(i), stamp)) return std::pair{i, *joint};
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("head follow: a joint standing off its goal for stall_s is named, at the first frame past it") {
  as::task::HeadFollowMonitor monitor;  // 1 s, 1 deg, 0.2 deg
  const Joints goal{0.0, 10 * one_deg, -10 * one_deg};
  // The left vergence stands at 5 deg, 5 deg short of its goal; the others are at theirs.
  const auto stuck = first_stuck(monitor, goal, [&](int) { return Joints{0.0, 5 * one_deg, -10 * one_deg}; }, 100);
  REQUIRE(stuck);
  CHECK(stuck->second == HeadJoint::vergence_left);
  CHECK(stuck->first == 26);  // 26 x 40 ms = 1.04 s after the first frame, the first past 1 s
}

TEST_CASE("head follow: a joint on its way, or one whose readings jitter at its goal, is not stuck") {
  as::task::HeadFollowMonitor monitor;
  const Joints goal{20 * one_deg, 10 * one_deg, -10 * one_deg};
  // The tilt turns at 10 deg/s (0.4 deg a frame) towards a goal 20 deg away: it takes 2 s.
  CHECK_FALSE(first_stuck(monitor, goal, [&](int i) { return Joints{std::min(20.0, 0.4 * i) * one_deg, 10 * one_deg, -10 * one_deg}; },
                          200));
  // Encoder noise of 0.05 deg around a goal 0.9 deg away (within the tolerance) for 8 s.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05 * one_deg);
  CHECK_FALSE(first_stuck(monitor, goal, [&](int) { return Joints{19.1 * one_deg + noise(rng), 10 * one_deg, -10 * one_deg}; }, 200));
}

TEST_CASE("head follow: a joint that stands off its goal with noisy readings is still stuck") {
  as::task::HeadFollowMonitor monitor;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02 * one_deg);  // the simulator's encoder noise
  const auto stuck =
      first_stuck(monitor, Joints{0.0, 0.0, 0.0}, [&](int) { return Joints{3 * one_deg + noise(rng), 0.0, 0.0}; }, 100);
  REQUIRE(stuck);
  CHECK(stuck->second == HeadJoint::tilt);
  CHECK(stuck->first == 26);
}

TEST_CASE("head follow: a joint that moves on again starts its stand anew") {
  as::task::HeadFollowMonitor monitor;
  // Stands 0.9 s at 2 deg, then steps 0.5 deg and stands again: 0.9 s + 1 s later it is stuck.
  const auto stuck = first_stuck(monitor, Joints{10 * one_deg, 0.0, 0.0},
                                 [&](int i) { return Joints{(i < 23 ? 2.0 : 2.5) * one_deg, 0.0, 0.0}; }, 100);
  REQUIRE(stuck);
  CHECK(stuck->first == 23 + 26);
}

TEST_CASE("head follow: nothing before the first command, nothing when switched off, bad thresholds refused") {
  as::task::HeadFollowMonitor monitor;
  for (int i = 0; i < 100; ++i) {
    CHECK_FALSE(monitor.update(Joints{0.5, 0.0, 0.0}, as::core::Stamp::from_seconds(0.04 * i)));
  }
  as::task::HeadFollowParameters off;
  off.stall_s = 0.0;
  as::task::HeadFollowMonitor switched_off(off);
  CHECK_FALSE(first_stuck(switched_off, Joints{0.0, 0.0, 0.0}, [&](int) { return Joints{0.5, 0.0, 0.0}; }, 100));
  as::task::HeadFollowParameters bad;
  bad.tolerance_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(as::task::HeadFollowMonitor(bad), as::core::InvalidArgument);
  bad = {};
  bad.stall_s = -1.0;
  CHECK_THROWS_AS(as::task::HeadFollowMonitor(bad), as::core::InvalidArgument);
  bad = {};
  bad.still_rad = 0.0;
  CHECK_THROWS_AS(as::task::HeadFollowMonitor(bad), as::core::InvalidArgument);
}
