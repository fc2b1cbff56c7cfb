#pragma once
/// \file
/// Acquisition timestamps: signed 64-bit nanoseconds (docs/architecture.md, "Conventions": frames). Algorithms
/// never read a clock; stamps are inputs, and the filter's time step is the difference of two.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "activesense/core/check.hpp"

namespace activesense::core {

/// A span of time in nanoseconds.
using Duration = std::chrono::duration<std::int64_t, std::nano>;

/// The acquisition time of a measurement, in nanoseconds since an epoch the source chooses
/// (device clock, ROS time, simulation time). Comparable, and subtractable into a Duration.
class Stamp {
 public:
  constexpr Stamp() = default;
  constexpr explicit Stamp(std::int64_t stamp_ns) : ns_(stamp_ns) {}

  /// From seconds; throws InvalidArgument for non-finite or unrepresentable values.
  static Stamp from_seconds(double seconds) {
    constexpr double limit_s = double(std::numeric_limits<std::int64_t>::max()) * 1e-9;
    require(std::isfinite(seconds) && std::abs(seconds) < limit_s, "seconds", seconds,
            "must be finite and within +-9.2e9 s");
    return Stamp(static_cast<std::int64_t>(std::llround(seconds * 1e9)));
  }

  /// From a steady-clock time point (CLOCK_MONOTONIC on Linux, the clock V4L2 stamps its
  /// buffers with): what device adapters stamp readings with.
  static Stamp from_steady(std::chrono::steady_clock::time_point time) {
    return Stamp(std::chrono::duration_cast<Duration>(time.time_since_epoch()).count());
  }

  constexpr std::int64_t ns() const { return ns_; }
  constexpr double seconds() const { return double(ns_) * 1e-9; }

  friend constexpr Duration operator-(Stamp a, Stamp b) { return Duration(a.ns_ - b.ns_); }
  friend constexpr Stamp operator+(Stamp a, Duration d) { return Stamp(a.ns_ + d.count()); }
  friend constexpr Stamp operator-(Stamp a, Duration d) { return Stamp(a.ns_ - d.count()); }
  friend constexpr bool operator==(Stamp a, Stamp b) { return a.ns_ == b.ns_; }
  friend constexpr bool operator!=(Stamp a, Stamp b) { return a.ns_ != b.ns_; }
  friend constexpr bool operator<(Stamp a, Stamp b) { return a.ns_ < b.ns_; }
  friend constexpr bool operator<=(Stamp a, Stamp b) { return a.ns_ <= b.ns_; }
  friend constexpr bool operator>(Stamp a, Stamp b) { return a.ns_ > b.ns_; }
  friend constexpr bool operator>=(Stamp a, Stamp b) { return a.ns_ >= b.ns_; }

 private:
  std::int64_t ns_ = 0;
};

/// A duration in seconds, in the precision of Scalar (for a filter's dt).
template <typename Scalar = double>
constexpr Scalar to_seconds(Duration d) {
  return Scalar(double(d.count()) * 1e-9);
}

/// The time from `earlier` to `later` in seconds (negative when they are out of order).
template <typename Scalar = double>
constexpr Scalar seconds_between(Stamp earlier, Stamp later) {
  return to_seconds<Scalar>(later - earlier);
}

}  // namespace activesense::core
