#pragma once
/// \file
/// When a device's reading should hold (docs/architecture.md, "Data flow of one frame"):
/// the newest the device has, or the one that held at a stamp, e.g. a frame's acquisition
/// stamp, so that the head's joint angles and the lenses' intrinsics belong to the images they
/// go with. Every reading call of the device interfaces (Head, Lens, Gripper, Base) takes one;
/// no side channel passes stamps between devices.
///
/// The contract a device keeps for `ReadingTime::at(s)`:
/// - ok: the reading that held at s, interpolated between the two samples around s or, where a
///   device says so, a sample taken within a tolerance of s it documents (a device that samples
///   on request: the one it takes now; a recording: the first it recorded at or after s). The
///   reading's `stamp` says when it was taken (s itself for an interpolated one).
/// - DeviceStatus::too_old: the device keeps no reading as old as s (its history no longer
///   reaches back to s).
/// - DeviceStatus::not_yet: no reading at or after s arrived within the timeout (the device
///   waits up to the timeout for one; a recording, which cannot grow, says so at once).
/// Devices that sample on request (a serial pan-tilt unit or servo, a V4L2 control, the
/// simulation) keep no history: they answer s with the reading they take now when s is at most
/// a tolerance in the past, wait for their clock to reach s when it is ahead of it, and say
/// too_old otherwise (hw::read_on_request, hw/on_request.hpp).

#include <optional>

#include "activesense/core/time.hpp"

namespace activesense::hw {

/// The time a reading is asked for: latest() or at(stamp). A plain value type.
class ReadingTime {
 public:
  /// The newest reading the device has.
  static constexpr ReadingTime latest() { return ReadingTime(std::nullopt); }
  /// The reading that held at `stamp`, in the clock the device stamps its readings with (for
  /// the readings that go with a frame: the frame's acquisition stamp).
  static constexpr ReadingTime at(core::Stamp stamp) { return ReadingTime(stamp); }

  /// The stamp asked for; none for latest().
  constexpr const std::optional<core::Stamp>& stamp() const { return stamp_; }

  friend constexpr bool operator==(const ReadingTime& a, const ReadingTime& b) { return a.stamp_ == b.stamp_; }
  friend constexpr bool operator!=(const ReadingTime& a, const ReadingTime& b) { return !(a == b); }

 private:
  constexpr explicit ReadingTime(std::optional<core::Stamp> stamp) : stamp_(stamp) {}
  std::optional<core::Stamp> stamp_;
};

}  // namespace activesense::hw
