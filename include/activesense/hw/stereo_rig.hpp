#pragma once
/// \file
/// Two cameras, two zoom lenses and the head combined into one synchronised StereoFrame
/// (docs/architecture.md, "Data flow of one frame"): both images, one stamp, and the
/// joint angles and intrinsics that held when they were taken.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <utility>

#include "activesense/geometry/stereo_cameras.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"

namespace activesense::hw {

/// A synchronised stereo observation with the device state at capture.
struct StereoFrame {
  cv::Mat left, right;
  core::Stamp stamp;  ///< the left image's acquisition stamp
  std::uint64_t sequence = 0;
  geometry::HeadJointState<double> joints;
  LensState left_lens, right_lens;

  /// Both cameras' poses and intrinsics at capture, for projection and the EKF.
  geometry::StereoCameras<double> cameras(const geometry::StereoHead<double>& head) const {
    return head.cameras(joints, left_lens.intrinsics, right_lens.intrinsics);
  }
};

/// Grabs both cameras until their stamps agree within `max_skew`, then reads the head and both
/// lenses at the left frame's stamp (ReadingTime::at). Holds references: the devices must
/// outlive the rig. Not thread-safe.
class StereoRig {
 public:
  StereoRig(Camera& left, Camera& right, Lens& left_lens, Lens& right_lens, Head& head,
            std::chrono::nanoseconds max_skew = std::chrono::milliseconds(5))
      : left_(left), right_(right), left_lens_(left_lens), right_lens_(right_lens), head_(head),
        max_skew_(max_skew) {}

  /// How far apart the two cameras' stamps of one pair may be.
  std::chrono::nanoseconds max_skew() const { return max_skew_; }
  /// Pairs dropped because their stamp was not after the last pair delivered.
  std::uint64_t dropped_out_of_order() const { return dropped_out_of_order_; }

  Camera& left_camera() { return left_; }
  Camera& right_camera() { return right_; }
  Lens& left_lens() { return left_lens_; }
  Lens& right_lens() { return right_lens_; }
  Head& head() { return head_; }

  /// The next synchronised frame. On any status but ok, `frame` is left as it was. A camera
  /// that lags is grabbed again (its older frame dropped) until the pair agrees or the timeout
  /// (timeout). A pair older than a device keeps readings for (too_old: a frame queued before
  /// the joint states began, a task far behind its topics) is dropped and the next one grabbed,
  /// and so is a pair not after the last one delivered (a driver repeating a frame, frames out
  /// of order, a clock that jumped back; counted in dropped_out_of_order()), until the timeout,
  /// when too_old reaches the caller (also when the last grab timed out); not_yet and the
  /// devices' failures reach it as they are.
  DeviceStatus grab(StereoFrame& frame, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const auto remaining = [&] {
      return std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                       deadline - std::chrono::steady_clock::now()));
    };
    bool stale = false;  // a pair was dropped as too old
    for (;;) {
      StereoFrame next;
      DeviceStatus status = grab_once(next, remaining);
      if (status == DeviceStatus::ok && delivered_ && next.stamp <= last_stamp_) {
        ++dropped_out_of_order_;
        status = DeviceStatus::too_old;
      }
      if (status == DeviceStatus::ok) {
        frame = std::move(next);
        last_stamp_ = frame.stamp;
        delivered_ = true;
        return status;
      }
      if (status == DeviceStatus::too_old) {
        stale = true;
        if (remaining() > std::chrono::nanoseconds(0)) continue;
      }
      // The deadline passed while the pairs were too old: that, not the camera's timeout.
      return stale && status == DeviceStatus::timeout ? DeviceStatus::too_old : status;
    }
  }

 private:
  // One pair and its readings; too_old for a pair the devices no longer know.
  template <typename Remaining>
  DeviceStatus grab_once(StereoFrame& frame, const Remaining& remaining) {
    Frame l, r;
    DeviceStatus status = left_.grab(l, remaining());
    if (status != DeviceStatus::ok) return status;
    if ((status = right_.grab(r, remaining())) != DeviceStatus::ok) return status;
    while (std::chrono::abs(l.stamp - r.stamp) > max_skew_) {
      if (remaining() == std::chrono::nanoseconds(0)) return DeviceStatus::timeout;
      status = l.stamp < r.stamp ? left_.grab(l, remaining()) : right_.grab(r, remaining());
      if (status != DeviceStatus::ok) return status;
    }
    HeadState head;
    LensState left_lens, right_lens;
    const ReadingTime capture = ReadingTime::at(l.stamp);
    if ((status = head_.read_state(head, capture, remaining())) != DeviceStatus::ok) return status;
    if ((status = left_lens_.read_state(left_lens, capture, remaining())) != DeviceStatus::ok) return status;
    if ((status = right_lens_.read_state(right_lens, capture, remaining())) != DeviceStatus::ok) return status;
    if (!head.joints.all_finite() || !std::isfinite(left_lens.intrinsics.fx) ||
        !std::isfinite(right_lens.intrinsics.fx)) {
      return DeviceStatus::invalid_reading;
    }
    frame.left = l.image;
    frame.right = r.image;
    frame.stamp = l.stamp;
    frame.sequence = l.sequence;
    frame.joints = head.joints;
    frame.left_lens = left_lens;
    frame.right_lens = right_lens;
    return DeviceStatus::ok;
  }

  Camera& left_;
  Camera& right_;
  Lens& left_lens_;
  Lens& right_lens_;
  Head& head_;
  std::chrono::nanoseconds max_skew_;
  core::Stamp last_stamp_;
  bool delivered_ = false;
  std::uint64_t dropped_out_of_order_ = 0;
};

}  // namespace activesense::hw
