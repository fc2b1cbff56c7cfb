#include "activesense/grip/movement_cost.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using activesense::core::deg_to_rad;
using activesense::grip::MovementCost;

TEMPLATE_TEST_CASE("movement cost follows eq. (8)", "[grip][movement_cost]", float, double) {
  using S = TestType;
  const MovementCost<S> cost{S(0.2), S(10)};
  CHECK(cost(S(0)) == S(0));
  CHECK(cost(deg_to_rad(S(90))) == Approx(S(0.2 * 10 * 90.0 / 360.0)));
  CHECK(cost(deg_to_rad(S(180))) == Approx(S(1.0)));
  // Beyond 180 degrees the shorter way round counts: 270 costs what 90 does.
  CHECK(cost(deg_to_rad(S(270))) == Approx(cost(deg_to_rad(S(90)))));
  CHECK(cost(deg_to_rad(S(-90))) == Approx(cost(deg_to_rad(S(90)))));
  CHECK(cost(deg_to_rad(S(450))) == Approx(cost(deg_to_rad(S(90)))));
  CHECK(MovementCost<S>{S(0), S(10)}(S(2)) == S(0));
  CHECK_THROWS_AS((MovementCost<S>{S(1.5), S(10)}.validate()), activesense::core::InvalidArgument);
  CHECK_THROWS_AS((MovementCost<S>{S(0.1), S(0)}.validate()), activesense::core::InvalidArgument);
}

TEMPLATE_TEST_CASE("movement cost is finite, at most MAX / 2, for the largest MAX", "[grip][movement_cost]", float,
                   double) {
  using S = TestType;
  const S max = std::numeric_limits<S>::max();
  const MovementCost<S> cost{S(1), max};
  for (int d = 0; d <= 360; d += 15) {
    INFO(d << " degrees");
    const S c = cost(deg_to_rad(S(d)));
    CHECK(std::isfinite(c));
    CHECK(c <= max / S(2));
  }
  CHECK(cost(deg_to_rad(S(180))) == Approx(max / S(2)).epsilon(1e-5));
}
