#pragma once
/// \file
/// Why a run of the gripping task failed, as a value: the phase it failed in, the cause, and
/// for a device the call and its status, or for the classifier its status. message() gives the
/// sentence for logs and reports; programs and tests decide on the fields.

#include <string>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/hw/status.hpp"
#include "activesense/task/head_follow_monitor.hpp"
#include "activesense/task/phase.hpp"

namespace activesense::task {

/// What ended a run as failed.
enum class FailureCause {
  device,          ///< a device call returned a status other than ok (`call`, `status`)
  no_target,       ///< the selector named no region, or the region cannot be tracked in both images
  target_lost,     ///< no tracker update for StereoTrackerParameters::lost_after_frames frames
  phase_timeout,   ///< the phase took longer than GrippingTaskParameters::phase_timeout_s
  classification,  ///< the classifier gave no pose (`classifier_status`): classify or locate phase
  no_grip_action,  ///< the grip policy has no action for the classified class and pose
  not_holding,     ///< the gripper closed without holding the object
  frame_limit,     ///< the run exceeded the frames run() was given
  head_not_following,  ///< a joint stood off its commanded goal (`joint`; HeadFollowMonitor): stuck
};

/// The device call that failed.
enum class DeviceCall { none, camera, base_odometry, base, head, left_lens, right_lens, gripper };

inline const char* to_string(FailureCause cause) {
  switch (cause) {
    case FailureCause::device: return "device";
    case FailureCause::no_target: return "no_target";
    case FailureCause::target_lost: return "target_lost";
    case FailureCause::phase_timeout: return "phase_timeout";
    case FailureCause::classification: return "classification";
    case FailureCause::no_grip_action: return "no_grip_action";
    case FailureCause::not_holding: return "not_holding";
    case FailureCause::frame_limit: return "frame_limit";
    case FailureCause::head_not_following: return "head_not_following";
  }
  return "unknown";
}

inline const char* to_string(DeviceCall call) {
  switch (call) {
    case DeviceCall::none: return "none";
    case DeviceCall::camera: return "camera";
    case DeviceCall::base_odometry: return "base odometry";
    case DeviceCall::base: return "base";
    case DeviceCall::head: return "head";
    case DeviceCall::left_lens: return "left lens";
    case DeviceCall::right_lens: return "right lens";
    case DeviceCall::gripper: return "gripper";
  }
  return "unknown";
}

/// A failed run's cause. Plain value type.
struct TaskFailure {
  Phase phase = Phase::select_target;  ///< the phase the run was in
  FailureCause cause = FailureCause::device;
  DeviceCall call = DeviceCall::none;                   ///< cause == device
  hw::DeviceStatus status = hw::DeviceStatus::ok;       ///< cause == device
  classify::ClassifyStatus classifier_status = classify::ClassifyStatus::ok;  ///< cause == classification
  HeadJoint joint = HeadJoint::tilt;                    ///< cause == head_not_following

  /// One sentence, e.g. "camera: timeout", "target lost in approach", "phase circle timed out".
  std::string message() const {
    switch (cause) {
      case FailureCause::device: return std::string(to_string(call)) + ": " + hw::to_string(status);
      case FailureCause::no_target: return "no target selected, or it cannot be tracked";
      case FailureCause::target_lost: return std::string("target lost in ") + to_string(phase);
      case FailureCause::phase_timeout: return std::string("phase ") + to_string(phase) + " timed out";
      case FailureCause::classification:
        return std::string(phase == Phase::locate ? "locating the object: " : "classification: ") +
               classify::to_string(classifier_status);
      case FailureCause::no_grip_action: return "the grip policy has no action for this class and pose";
      case FailureCause::not_holding: return "the gripper closed without holding the object";
      case FailureCause::frame_limit: return "the run exceeded max_frames";
      case FailureCause::head_not_following:
        return std::string("the head's ") + to_string(joint) + " does not follow its command (stuck)";
    }
    return "unknown failure";
  }
};

}  // namespace activesense::task
