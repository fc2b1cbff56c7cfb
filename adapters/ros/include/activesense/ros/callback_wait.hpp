#pragma once
/// \file
/// How the topic devices wait: each serves its own callback queue until what it waits for has
/// arrived or a deadline passes (no spinner thread; a timeout on every
/// blocking call).

#include <algorithm>
#include <chrono>

#include <ros/callback_queue.h>
#include <ros/init.h>

namespace activesense::ros {

/// Serves `queue` until `ready()` holds (true) or `deadline` passes or ROS shuts down (false).
/// Serves what is queued at least once, even after the deadline.
template <typename Ready>
bool serve_until(::ros::CallbackQueue& queue, std::chrono::steady_clock::time_point deadline, Ready ready) {
  queue.callAvailable();
  while (!ready()) {
    const auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::steady_clock::duration(0) || !::ros::ok()) return false;
    queue.callAvailable(::ros::WallDuration(std::chrono::duration<double>(remaining).count()));
  }
  return true;
}

}  // namespace activesense::ros
