#pragma once
/// \file
/// The control-table items of ROBOTIS X-series servos (XL430, XM430, XM540, XH430, ...; e-manual,
/// "Control Table of RAM/EEPROM Area") that the adapters use, and the unit conversions.

#include <cmath>
#include <cstdint>

namespace activesense::dynamixel::xseries {

/// A control-table item: address and size in bytes.
struct Item {
  std::uint16_t address;
  int bytes;
};

inline constexpr Item operating_mode{11, 1};   ///< 3: position, 5: current-based position (EEPROM: torque off)
inline constexpr Item current_limit{38, 2};
inline constexpr Item max_position_limit{48, 4};
inline constexpr Item min_position_limit{52, 4};
inline constexpr Item torque_enable{64, 1};
inline constexpr Item hardware_error_status{70, 1};
inline constexpr Item goal_current{102, 2};
inline constexpr Item profile_velocity{112, 4};  ///< 0.229 rev/min per unit, 0 = as fast as possible
inline constexpr Item goal_position{116, 4};
inline constexpr Item moving{122, 1};
inline constexpr Item present_current{126, 2};   ///< signed
inline constexpr Item present_position{132, 4};  ///< signed

/// One read covers moving (122) .. present position (132..135): 14 bytes.
inline constexpr Item feedback_block{122, 14};

inline constexpr std::uint8_t mode_position = 3;
inline constexpr std::uint8_t mode_current_based_position = 5;

/// The unit conversions of one servo model.
struct ServoUnits {
  double steps_per_revolution = 4096.0;  ///< 0.088 deg per step
  double zero_position = 2048.0;         ///< the step count at 0 rad (the horn's centre)
  double velocity_rpm_per_unit = 0.229;
  double current_ma_per_unit = 2.69;     ///< XM430; XL430 reports load in 0.1 % instead

  double to_rad(std::int32_t steps) const {
    return (double(steps) - zero_position) * 2.0 * 3.14159265358979323846 / steps_per_revolution;
  }
  double to_steps(double rad) const { return rad * steps_per_revolution / (2.0 * 3.14159265358979323846) + zero_position; }
  /// rad/s -> profile-velocity units (at least 1: 0 would mean "unlimited").
  std::uint32_t to_velocity_units(double rad_s) const {
    const double rpm = rad_s * 60.0 / (2.0 * 3.14159265358979323846);
    return static_cast<std::uint32_t>(std::fmax(1.0, std::round(rpm / velocity_rpm_per_unit)));
  }
};

}  // namespace activesense::dynamixel::xseries
