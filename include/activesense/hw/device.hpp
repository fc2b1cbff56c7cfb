#pragma once
/// \file
/// The lifecycle every adapter shares (docs/architecture.md, "Conventions"): unconfigured ->
/// configure() -> inactive -> activate() -> active -> deactivate() -> inactive. Commands and
/// reads of a device that is not active return DeviceStatus::not_active. Devices are
/// non-copyable and non-movable: they own connections and are referred to by the task layer.

#include "activesense/hw/status.hpp"

namespace activesense::hw {

/// Where a device is in its lifecycle.
enum class LifecycleState { unconfigured, inactive, active };

/// Base of every device interface. Derived adapters implement on_configure(), on_activate()
/// and on_deactivate(); the public calls check and advance the state. Not thread-safe unless
/// an adapter says otherwise.
class Device {
 public:
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  Device(Device&&) = delete;
  Device& operator=(Device&&) = delete;
  virtual ~Device() = default;

  /// Opens the connection and reads the device's parameters. Allowed when unconfigured or
  /// inactive (re-configure).
  DeviceStatus configure() {
    if (state_ == LifecycleState::active) return DeviceStatus::not_active;
    const DeviceStatus status = on_configure();
    if (status == DeviceStatus::ok) state_ = LifecycleState::inactive;
    return status;
  }

  /// Starts streaming or enables the motors. Requires a configured device.
  DeviceStatus activate() {
    if (state_ == LifecycleState::active) return DeviceStatus::ok;
    if (state_ != LifecycleState::inactive) return DeviceStatus::not_active;
    const DeviceStatus status = on_activate();
    if (status == DeviceStatus::ok) state_ = LifecycleState::active;
    return status;
  }

  /// Stops streaming or disables the motors; the device stays configured.
  DeviceStatus deactivate() {
    if (state_ != LifecycleState::active) return DeviceStatus::ok;
    const DeviceStatus status = on_deactivate();
    state_ = LifecycleState::inactive;
    return status;
  }

  LifecycleState lifecycle_state() const { return state_; }
  bool active() const { return state_ == LifecycleState::active; }

 protected:
  virtual DeviceStatus on_configure() { return DeviceStatus::ok; }
  virtual DeviceStatus on_activate() { return DeviceStatus::ok; }
  virtual DeviceStatus on_deactivate() { return DeviceStatus::ok; }

 private:
  LifecycleState state_ = LifecycleState::unconfigured;
};

/// Configures and activates a device: the usual bring-up.
inline DeviceStatus bring_up(Device& device) {
  const DeviceStatus status = device.configure();
  return status == DeviceStatus::ok ? device.activate() : status;
}

}  // namespace activesense::hw
