#include "activesense/head/limit_sweep.hpp"

#include <thread>
#include <vector>

namespace activesense::head {

hw::DeviceStatus sweep_limits(hw::Head& head, const SweepSettings& settings,
                              const std::function<void(const SweepStop&)>& report) {
  if (!(settings.fraction > 0.0 && settings.fraction <= 1.0)) return hw::DeviceStatus::invalid_argument;
  const auto& limits = head.limits();
  const double f = settings.fraction;
  using Q = geometry::HeadJointState<double>;
  const Q zero{};
  std::vector<std::pair<std::string, Q>> stops{{"all", zero}};
  stops.push_back({"tilt", Q{f * limits.tilt_min_rad, 0.0, 0.0}});
  stops.push_back({"tilt", Q{f * limits.tilt_max_rad, 0.0, 0.0}});
  stops.push_back({"vergence_left", Q{0.0, f * limits.vergence_min_rad, 0.0}});
  stops.push_back({"vergence_left", Q{0.0, f * limits.vergence_max_rad, 0.0}});
  stops.push_back({"vergence_right", Q{0.0, 0.0, f * limits.vergence_min_rad}});
  stops.push_back({"vergence_right", Q{0.0, 0.0, f * limits.vergence_max_rad}});
  stops.push_back({"all", zero});
  for (const auto& [joint, goal] : stops) {
    const auto start = std::chrono::steady_clock::now();
    hw::DeviceStatus status = head.command(goal, settings.speeds, settings.settle_timeout);
    if (status != hw::DeviceStatus::ok) return status;
    hw::HeadState state;
    // A device may report "not moving" before it started: wait one period first.
    do {
      std::this_thread::sleep_for(settings.poll_period);
      status = head.read_state(state, hw::ReadingTime::latest(), settings.settle_timeout);
      if (status != hw::DeviceStatus::ok) return status;
      if (std::chrono::steady_clock::now() - start > settings.settle_timeout) return hw::DeviceStatus::timeout;
    } while (state.moving);
    report({joint, goal, state.joints, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::head
