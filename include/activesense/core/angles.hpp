#pragma once
/// \file
/// Angles in radians: wrapping, circular differences, and degree conversion for I/O.
///
/// The API is in radians throughout (docs/architecture.md, "Conventions": units); degrees appear only at I/O
/// boundaries. The grip planner's poses and actions (eq. (6), (7), (13) of the paper) live on
/// the circle, and their distances (eq. (14)) must be circular: circular_difference() is that
/// distance with its sign. Non-finite input yields NaN (never a silently wrapped number).

#include <cmath>
#include <limits>
#include <type_traits>

namespace activesense::core {

/// pi in the precision of Scalar.
template <typename Scalar>
inline constexpr Scalar pi = Scalar(3.141592653589793238462643383279502884L);

/// 2 pi in the precision of Scalar.
template <typename Scalar>
inline constexpr Scalar two_pi = Scalar(6.283185307179586476925286766559005768L);

/// Degrees to radians (for reading configuration and reports).
template <typename Scalar>
constexpr Scalar deg_to_rad(Scalar degrees) {
  static_assert(std::is_floating_point_v<Scalar>, "angles are floating point");
  return degrees * (pi<Scalar> / Scalar(180));
}

/// Radians to degrees (for writing reports).
template <typename Scalar>
constexpr Scalar rad_to_deg(Scalar radians) {
  static_assert(std::is_floating_point_v<Scalar>, "angles are floating point");
  return radians * (Scalar(180) / pi<Scalar>);
}

/// The angle wrapped to [0, 2 pi). NaN for non-finite input.
template <typename Scalar>
Scalar wrap_two_pi(Scalar radians) {
  static_assert(std::is_floating_point_v<Scalar>, "angles are floating point");
  if (!std::isfinite(radians)) return std::numeric_limits<Scalar>::quiet_NaN();
  Scalar wrapped = std::fmod(radians, two_pi<Scalar>);
  if (wrapped < Scalar(0)) wrapped += two_pi<Scalar>;
  // A tiny negative input plus 2 pi rounds to exactly 2 pi, which is outside the range.
  if (wrapped >= two_pi<Scalar>) wrapped = Scalar(0);
  return wrapped;
}

/// The angle wrapped to (-pi, pi]. NaN for non-finite input.
template <typename Scalar>
Scalar wrap_pi(Scalar radians) {
  Scalar wrapped = wrap_two_pi(radians);
  if (wrapped > pi<Scalar>) wrapped -= two_pi<Scalar>;
  return wrapped;
}

/// The signed circular difference a - b, in (-pi, pi]: the shortest rotation that takes b to a.
template <typename Scalar>
Scalar circular_difference(Scalar a, Scalar b) {
  return wrap_pi(a - b);
}

/// The unsigned circular distance between a and b, in [0, pi].
template <typename Scalar>
Scalar circular_distance(Scalar a, Scalar b) {
  return std::abs(circular_difference(a, b));
}

}  // namespace activesense::core
