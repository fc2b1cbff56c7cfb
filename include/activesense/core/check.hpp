#pragma once
/// \file
/// Argument checks for constructors and configuration: each throws core::InvalidArgument with a
/// message that names the offending parameter and the value it had, e.g.
/// `activesense: dt_s must be positive, got -0.01`.

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "activesense/core/error.hpp"

namespace activesense::core {

namespace detail {

template <typename Value>
std::string describe(const Value& value) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << value;
  return out.str();
}

}  // namespace detail

/// Throws InvalidArgument("activesense: <name> <requirement>, got <value>") unless `ok`.
template <typename Value>
void require(bool ok, std::string_view name, const Value& value, std::string_view requirement) {
  if (!ok) {
    throw InvalidArgument("activesense: " + std::string(name) + " " + std::string(requirement) +
                          ", got " + detail::describe(value));
  }
}

/// Requires a finite value (no NaN, no infinity).
template <typename Scalar>
void require_finite(std::string_view name, Scalar value) {
  require(std::isfinite(value), name, value, "must be finite");
}

/// Requires a finite value > 0.
template <typename Scalar>
void require_positive(std::string_view name, Scalar value) {
  require(std::isfinite(value) && value > Scalar(0), name, value, "must be positive and finite");
}

/// Requires a finite value >= 0.
template <typename Scalar>
void require_non_negative(std::string_view name, Scalar value) {
  require(std::isfinite(value) && value >= Scalar(0), name, value,
          "must be non-negative and finite");
}

/// Requires lo <= value <= hi (and a finite value).
template <typename Scalar>
void require_in_range(std::string_view name, Scalar value, Scalar lo, Scalar hi) {
  require(std::isfinite(value) && value >= lo && value <= hi, name, value,
          "must lie in [" + detail::describe(lo) + ", " + detail::describe(hi) + "]");
}

/// Requires every coefficient of an Eigen expression to be finite.
template <typename Derived>
void require_all_finite(std::string_view name, const Eigen::DenseBase<Derived>& values) {
  if (!values.allFinite()) {
    throw InvalidArgument("activesense: " + std::string(name) +
                          " must have finite coefficients, got a non-finite one");
  }
}

}  // namespace activesense::core
