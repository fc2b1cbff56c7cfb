#pragma once
/// \file
/// Time-ordered readings (joint samples, odometry, camera_info) looked up at a stamp: what the
/// topic devices and the bag replay answer a hw::ReadingTime with.

#include <algorithm>
#include <deque>
#include <iterator>
#include <limits>
#include <utility>

#include "activesense/core/time.hpp"
#include "activesense/hw/status.hpp"

namespace activesense::ros {

/// Readings in stamp order, the oldest dropped beyond `capacity`.
template <typename Value>
class StampedHistory {
 public:
  explicit StampedHistory(std::size_t capacity = std::numeric_limits<std::size_t>::max()) : capacity_(capacity) {}

  /// Inserts in stamp order (publishers may interleave); a reading older than all kept ones
  /// when the history is full is dropped.
  void insert(core::Stamp stamp, Value value) {
    if (!entries_.empty() && stamp < entries_.front().first && entries_.size() >= capacity_) return;
    auto position = entries_.end();
    while (position != entries_.begin() && std::prev(position)->first > stamp) --position;
    entries_.insert(position, {stamp, std::move(value)});
    while (entries_.size() > capacity_) entries_.pop_front();
  }

  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  core::Stamp latest_stamp() const { return entries_.back().first; }
  const Value& latest() const { return entries_.back().second; }

  /// The reading at `stamp` (the hw::ReadingTime contract): the one kept at that stamp, or
  /// `interpolate(before, after, fraction, stamp)` of the two around it, `fraction` in (0, 1)
  /// the share of the way from `before` to `after`. too_old when `stamp` is older than every
  /// reading kept, not_yet when it is newer than all (or none is kept); `value` is then unchanged.
  template <typename Interpolate>
  hw::DeviceStatus at(core::Stamp stamp, Value& value, Interpolate interpolate) const {
    if (entries_.empty() || stamp > entries_.back().first) return hw::DeviceStatus::not_yet;
    if (stamp < entries_.front().first) return hw::DeviceStatus::too_old;
    const auto after = std::lower_bound(entries_.begin(), entries_.end(), stamp,
                                        [](const auto& entry, core::Stamp t) { return entry.first < t; });
    if (after->first == stamp) {
      value = after->second;
    } else {
      const auto& before = *std::prev(after);
      const double fraction = double((stamp - before.first).count()) / double((after->first - before.first).count());
      value = interpolate(before.second, after->second, fraction, stamp);
    }
    return hw::DeviceStatus::ok;
  }

  /// The last reading at or before `stamp`, or the first when all are later: what is in force
  /// at `stamp` (a camera_info). Requires !empty().
  const Value& in_force(core::Stamp stamp) const {
    const auto later = std::upper_bound(entries_.begin(), entries_.end(), stamp,
                                        [](core::Stamp t, const auto& entry) { return t < entry.first; });
    return later == entries_.begin() ? entries_.front().second : std::prev(later)->second;
  }

 private:
  std::size_t capacity_;
  std::deque<std::pair<core::Stamp, Value>> entries_;
};

}  // namespace activesense::ros
