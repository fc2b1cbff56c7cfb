#pragma once
/// \file
/// The ReadingTime contract (hw/reading_time.hpp) for devices that sample on request: a serial
/// pan-tilt unit or servo, a V4L2 zoom control, the simulation. They keep no history, so they
/// answer at(s) with the reading they take now when s is at most a tolerance in the past, wait
/// for their clock to reach s when s is ahead of it, and say too_old otherwise.

#include <algorithm>
#include <chrono>
#include <thread>

#include "activesense/core/time.hpp"
#include "activesense/hw/reading_time.hpp"
#include "activesense/hw/status.hpp"

namespace activesense::hw {

/// How far in the past a stamp may lie for a device that samples on request to answer it with
/// its current reading: a camera's latency from exposure to the reading of the head and lenses
/// (driver queue, transport, the task's own work) at 25-30 frames per second.
inline constexpr std::chrono::milliseconds on_request_tolerance{100};

/// The steady clock as a stamp: CLOCK_MONOTONIC on Linux, which V4L2 stamps frames with and
/// device adapters their readings (core::Stamp::from_steady).
struct SteadyStamp {
  core::Stamp operator()() const { return core::Stamp::from_steady(std::chrono::steady_clock::now()); }
};

/// Answers `when` for a device that samples on request. `read(std::chrono::nanoseconds left)`
/// takes the reading with the time left and returns its status; `now()` is the device's clock,
/// the one its readings are stamped with (the steady clock by default; the simulation's time for
/// the sim). latest(): read. at(s): too_old when s is older than now() - `tolerance`, nothing
/// read; when s is ahead of now(), waits (sleeping, up to `timeout`) until now() reaches it, and
/// is not_yet when the timeout passes first; then read. The reading so taken is stamped at or
/// after s, at most `tolerance` after it when s was already past.
template <typename Read, typename Now = SteadyStamp>
DeviceStatus read_on_request(ReadingTime when, std::chrono::nanoseconds timeout, std::chrono::nanoseconds tolerance,
                             Read read, Now now = {}) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto left = [&] {
    return std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                     deadline - std::chrono::steady_clock::now()));
  };
  if (const auto& stamp = when.stamp()) {
    if (*stamp < now() - tolerance) return DeviceStatus::too_old;
    for (core::Stamp clock = now(); clock < *stamp; clock = now()) {
      if (left() == std::chrono::nanoseconds(0)) return DeviceStatus::not_yet;
      std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(left(), *stamp - clock));
    }
  }
  return read(left());
}

}  // namespace activesense::hw
