#include "activesense/core/monotone_cubic.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

using activesense::core::InvalidArgument;
using activesense::core::MonotoneCubic;

TEMPLATE_TEST_CASE("monotone cubic passes through its knots and is exact on lines", "[core][monotone_cubic]",
                   float, double) {
  using S = TestType;
  const MonotoneCubic<S> line({S(0), S(1), S(3), S(4)}, {S(1), S(3), S(7), S(9)});
  for (S x = S(0); x <= S(4); x += S(0.125)) REQUIRE(line(x) == Approx(S(1) + S(2) * x).epsilon(1e-5));
  const std::vector<S> xs{S(0), S(100), S(250), S(600), S(1000)};
  const std::vector<S> ys{S(500), S(700), S(1400), S(3000), S(5000)};
  const MonotoneCubic<S> table(xs, ys);
  for (std::size_t i = 0; i < xs.size(); ++i) CHECK(table(xs[i]) == Approx(ys[i]));
  CHECK(table.front() == S(0));
  CHECK(table.back() == S(1000));
}

TEMPLATE_TEST_CASE("monotone cubic neither overshoots nor breaks monotonicity", "[core][monotone_cubic]", float,
                   double) {
  using S = TestType;
  // A step-like table: an unconstrained cubic spline overshoots here.
  const MonotoneCubic<S> step({S(0), S(1), S(2), S(3), S(4)}, {S(0), S(0), S(1), S(1), S(1)});
  S previous = step(S(0));
  for (int i = 0; i <= 4000; ++i) {
    const S y = step(S(i) / S(1000));
    REQUIRE(y >= S(0));
    REQUIRE(y <= S(1));
    REQUIRE(y >= previous);
    previous = y;
  }
  // Flat on the flat parts.
  CHECK(step(S(0.5)) == S(0));
  CHECK(step(S(3.5)) == S(1));
}

TEMPLATE_TEST_CASE("monotone cubic clamps outside the knots and inverts exactly", "[core][monotone_cubic]",
                   float, double) {
  using S = TestType;
  const MonotoneCubic<S> f({S(0), S(200), S(500), S(1000)}, {S(400), S(900), S(1800), S(4000)});
  CHECK(f(S(-5)) == S(400));
  CHECK(f(S(2000)) == S(4000));
  CHECK(std::isnan(f(std::numeric_limits<S>::quiet_NaN())));
  REQUIRE(f.strictly_monotone());
  for (int i = 0; i <= 100; ++i) {
    const S x = S(10 * i);
    REQUIRE(f.inverse(f(x)) == Approx(x).margin(std::is_same_v<S, float> ? 2e-3 : 1e-9));
  }
  CHECK(f.inverse(S(100)) == S(0));
  CHECK(f.inverse(S(9999)) == S(1000));
  // Decreasing data invert too.
  const MonotoneCubic<S> down({S(0), S(1), S(2)}, {S(5), S(2), S(1)});
  CHECK(down.inverse(down(S(0.3))) == Approx(S(0.3)).margin(1e-4));
}

TEMPLATE_TEST_CASE("monotone cubic rejects bad tables", "[core][monotone_cubic]", float, double) {
  using S = TestType;
  CHECK_THROWS_AS(MonotoneCubic<S>({S(0)}, {S(1)}), InvalidArgument);
  CHECK_THROWS_WITH(MonotoneCubic<S>({S(0), S(1), S(1)}, {S(0), S(1), S(2)}),
                    Catch::Contains("must be larger than the one before"));
  CHECK_THROWS_AS(MonotoneCubic<S>({S(0), S(1)}, {S(0)}), InvalidArgument);
  CHECK_THROWS_AS(MonotoneCubic<S>({S(0), std::numeric_limits<S>::quiet_NaN()}, {S(0), S(1)}), InvalidArgument);
  const MonotoneCubic<S> bump({S(0), S(1), S(2)}, {S(0), S(1), S(0)});
  CHECK_FALSE(bump.strictly_monotone());
  CHECK_THROWS_AS(bump.inverse(S(0.5)), InvalidArgument);
}
