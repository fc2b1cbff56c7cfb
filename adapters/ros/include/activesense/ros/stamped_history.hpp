#pragma once
/// \file
/// Time-ordered readings (joint samples, odometry, camera_info) looked up at a stamp: what the
/// topic devices and the bag replay answer with when the frame being processed is older than
/// the latest reading.

#include <algorithm>
#include <deque>
#include <iterator>
#include <limits>
#include <utility>

#include "activesense/core/time.hpp"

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

  /// The last reading at or before `stamp`, or the first when all are later. Requires !empty().
  const Value& at(core::Stamp stamp) const {
    const auto later = std::upper_bound(entries_.begin(), entries_.end(), stamp,
                                        [](core::Stamp t, const auto& entry) { return t < entry.first; });
    return later == entries_.begin() ? entries_.front().second : std::prev(later)->second;
  }

 private:
  std::size_t capacity_;
  std::deque<std::pair<core::Stamp, Value>> entries_;
};

}  // namespace activesense::ros
