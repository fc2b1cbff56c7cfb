#include "activesense/core/check.hpp"

#include <limits>
#include <string>

#include <Eigen/Core>
#include <catch2/catch.hpp>

using activesense::core::InvalidArgument;
namespace core = activesense::core;

TEMPLATE_TEST_CASE("checks accept valid values", "[core][check]", float, double) {
  using S = TestType;
  CHECK_NOTHROW(core::require_finite("x", S(-3)));
  CHECK_NOTHROW(core::require_positive("dt_s", S(1e-6)));
  CHECK_NOTHROW(core::require_non_negative("sigma_px", S(0)));
  CHECK_NOTHROW(core::require_in_range("ratio", S(0.5), S(0), S(1)));
  CHECK_NOTHROW(core::require_in_range("ratio", S(1), S(0), S(1)));
  CHECK_NOTHROW(core::require_all_finite("R", Eigen::Matrix<S, 2, 2>::Identity()));
}

TEMPLATE_TEST_CASE("checks reject bad values with the parameter's name and value",
                   "[core][check]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(core::require_finite("x", nan), InvalidArgument);
  CHECK_THROWS_WITH(core::require_positive("dt_s", S(-0.25)),
                    "activesense: dt_s must be positive and finite, got -0.25");
  CHECK_THROWS_WITH(core::require_positive("dt_s", S(0)),
                    "activesense: dt_s must be positive and finite, got 0");
  CHECK_THROWS_AS(core::require_positive("dt_s", std::numeric_limits<S>::infinity()),
                  InvalidArgument);
  CHECK_THROWS_AS(core::require_non_negative("sigma_px", S(-1)), InvalidArgument);
  CHECK_THROWS_WITH(core::require_in_range("ratio", S(2), S(0), S(1)),
                    "activesense: ratio must lie in [0, 1], got 2");
  CHECK_THROWS_AS(core::require_in_range("ratio", nan, S(0), S(1)), InvalidArgument);
  Eigen::Matrix<S, 2, 2> r = Eigen::Matrix<S, 2, 2>::Identity();
  r(1, 0) = nan;
  CHECK_THROWS_WITH(core::require_all_finite("R", r),
                    "activesense: R must have finite coefficients, got a non-finite one");
}

TEST_CASE("InvalidArgument is a std::invalid_argument", "[core][check]") {
  CHECK_THROWS_AS(core::require(false, "levels", 0, "must be at least 1"), std::invalid_argument);
  CHECK_THROWS_WITH(core::require(false, "levels", 0, "must be at least 1"),
                    "activesense: levels must be at least 1, got 0");
  CHECK_NOTHROW(core::require(true, "levels", 3, "must be at least 1"));
}
