#pragma once
/// \file
/// Bring-up of a real head: each joint in turn travels to (a fraction of) its lower and upper
/// limit and back to zero while the others hold zero, and every stop is reported with the
/// joint readings, so that directions, zeros and limits can be checked against the head's
/// configuration before the task runs (docs/bring-up.md).

#include <chrono>
#include <functional>
#include <string>

#include "activesense/hw/head.hpp"

namespace activesense::head {

/// How to sweep.
struct SweepSettings {
  double fraction = 0.8;       ///< of each limit, in (0, 1]
  hw::HeadSpeeds speeds;       ///< zero: the devices' default speeds
  std::chrono::milliseconds settle_timeout{10000};  ///< per stop
  std::chrono::milliseconds poll_period{20};
};

/// One stop of the sweep.
struct SweepStop {
  std::string joint;                          ///< "tilt", "vergence_left", "vergence_right", or "all" (zero)
  geometry::HeadJointState<double> goal;
  geometry::HeadJointState<double> reached;   ///< the reading once the head stopped
  double seconds = 0.0;                       ///< from the command to the stop
};

/// Runs the sweep on an active head: 8 stops (all joints at zero; tilt to its lower, then upper
/// limit; the same for the left and the right vergence; all at zero again), calling `report`
/// after each. Returns the first
/// failing status (invalid_argument when a goal is beyond a device's own limits, timeout when the
/// head does not settle within settle_timeout), ok when every stop was reached.
hw::DeviceStatus sweep_limits(hw::Head& head, const SweepSettings& settings,
                              const std::function<void(const SweepStop&)>& report);

}  // namespace activesense::head
