// The failure values and their sentences.
#include <catch2/catch.hpp>

#include "activesense/task/task_failure.hpp"

namespace as = activesense;
using as::task::FailureCause;
using as::task::Phase;

TEST_CASE("task failure: each cause says what happened, naming the device, the phase or the classifier") {
  as::task::TaskFailure f;
  f.phase = Phase::circle;
  f.cause = FailureCause::device;
  f.call = as::task::DeviceCall::left_lens;
  f.status = as::hw::DeviceStatus::timeout;
  CHECK(f.message() == "left lens: timeout");
  f.call = as::task::DeviceCall::base_odometry;
  f.status = as::hw::DeviceStatus::invalid_reading;
  CHECK(f.message() == "base odometry: invalid_reading");
  f.cause = FailureCause::target_lost;
  CHECK(f.message() == "target lost in circle");
  f.cause = FailureCause::phase_timeout;
  CHECK(f.message() == "phase circle timed out");
  f.cause = FailureCause::classification;
  f.classifier_status = as::classify::ClassifyStatus::wrong_size;
  f.phase = Phase::classify;
  CHECK(f.message() == "classification: wrong_size");
  f.phase = Phase::locate;
  CHECK(f.message() == "locating the object: wrong_size");
  f.cause = FailureCause::head_not_following;
  f.joint = as::task::HeadJoint::vergence_left;
  CHECK(f.message() == "the head's left vergence does not follow its command (stuck)");
  CHECK(std::string(as::task::to_string(f.cause)) == "head_not_following");
  for (const FailureCause cause : {FailureCause::no_target, FailureCause::no_grip_action, FailureCause::not_holding,
                                   FailureCause::frame_limit}) {
    f.cause = cause;
    CHECK_FALSE(f.message().empty());
    CHECK(std::string(as::task::to_string(cause)) != "unknown");
  }
}

TEST_CASE("task phases: early phases, tracking and driving phases") {
  CHECK(as::task::early_phase(Phase::classify));
  CHECK_FALSE(as::task::early_phase(Phase::plan_grip));
  CHECK(as::task::tracking_needed(Phase::final_approach));
  CHECK_FALSE(as::task::tracking_needed(Phase::grip));
  CHECK(as::task::base_follows_target(Phase::circle));
  CHECK_FALSE(as::task::base_follows_target(Phase::classify));
  for (int p = 0; p <= int(Phase::failed); ++p) CHECK(std::string(as::task::to_string(Phase(p))) != "unknown");
}
