#pragma once
/// \file
/// The outcome of a device call (docs/architecture.md, "Conventions": errors in two tiers): a timeout, a fault or a
/// device in the wrong lifecycle state is a status the caller handles, never an exception.

#include <string>

namespace activesense::hw {

/// What a device call did.
enum class DeviceStatus {
  ok,
  timeout,           ///< nothing arrived, or the motion did not finish, within the timeout
  fault,             ///< the device reported an error or stopped answering
  not_active,        ///< the device is not in the active lifecycle state
  invalid_argument,  ///< the command was non-finite or outside the device's limits; nothing was sent
  invalid_reading,   ///< the device answered with a non-finite or malformed value
  end_of_stream,     ///< a recording or file source has no more data
  unsupported,       ///< this device cannot do that (e.g. a fixed-focus camera asked to zoom)
  too_old,           ///< the device keeps no reading as old as the stamp asked for (hw::ReadingTime)
  not_yet,           ///< no reading at or after the stamp asked for arrived within the timeout
};

/// A short lower-case name for logs and reports.
inline const char* to_string(DeviceStatus status) {
  switch (status) {
    case DeviceStatus::ok: return "ok";
    case DeviceStatus::timeout: return "timeout";
    case DeviceStatus::fault: return "fault";
    case DeviceStatus::not_active: return "not_active";
    case DeviceStatus::invalid_argument: return "invalid_argument";
    case DeviceStatus::invalid_reading: return "invalid_reading";
    case DeviceStatus::end_of_stream: return "end_of_stream";
    case DeviceStatus::unsupported: return "unsupported";
    case DeviceStatus::too_old: return "too_old";
    case DeviceStatus::not_yet: return "not_yet";
  }
  return "unknown";
}

}  // namespace activesense::hw
