#include "activesense/grip/policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "activesense/grip/monte_carlo.hpp"
#include "support/grip_world.hpp"

using activesense::core::circular_difference;
using activesense::core::deg_to_rad;
using activesense::core::rad_to_deg;
using activesense::grip::ActionValueFunction;
using activesense::grip::CostHandling;
using activesense::grip::DecisionStatus;
using activesense::grip::GripPolicy;
using activesense::grip::GripState;
using activesense::grip::KernelRegression;
using activesense::grip::LearnerParameters;
using activesense::grip::MonteCarloLearner;
using activesense::grip::MovementCost;

namespace {

// The paper's Fig. 9 situation: the robot trained in front of the object, whose pose was
// classified near 38 degrees (a deterministic grid of poses 38 +- 10 and of actions every 0.5
// degree, noise-free ratings), queried at exactly 38 degrees. Returns the planned grip angle
// pose + action in degrees.
double planned_grip_deg(double m, CostHandling handling) {
  activesense::test::GripWorld world;
  world.cost.weight = m;
  LearnerParameters<double> parameters;
  parameters.cost = world.cost;
  parameters.cost_handling = handling;
  parameters.kernel.width_rad = deg_to_rad(3.0);
  MonteCarloLearner<double> learner(parameters);
  for (int p = -10; p <= 10; p += 2) {
    const double pose = deg_to_rad(38.0 + p);
    for (int i = 0; i < 720; ++i) {
      const double action = deg_to_rad(0.5 * i);
      learner.add_episode({{0, pose, action, world.rating(pose + action)}});
    }
  }
  const auto decision = learner.policy().decide({0, deg_to_rad(38.0)});
  REQUIRE(decision.ok());
  return rad_to_deg(activesense::core::wrap_two_pi(deg_to_rad(38.0) + decision.action_rad));
}

}  // namespace

TEST_CASE("policy: Fig. 9, the closer grip direction, shifted toward less movement as m grows", "[grip][policy]") {
  for (auto handling : {CostHandling::in_returns, CostHandling::decoupled}) {
    INFO("cost handling " << to_string(handling));
    const double none = planned_grip_deg(0.0, handling);
    const double some = planned_grip_deg(0.3, handling);
    const double more = planned_grip_deg(1.0, handling);
    INFO("planned grip at m = 0: " << none << ", 0.3: " << some << ", 1.0: " << more << " degrees");
    // The grip at 90 degrees (52 degrees away) wins over the one at 270 (128 away).
    CHECK(std::abs(none - 90.0) < 0.1);
    CHECK(std::abs(some - 90.0) < 5.0);
    CHECK(std::abs(more - 90.0) < 5.0);
    // The cost pulls the grip toward the current pose (38 degrees): below 90, more so with m.
    CHECK(some < none - 0.05);
    CHECK(more < some - 0.05);
  }
}

namespace {

// A learner trained as in section 3.1 on poses all round the object: uniform true poses, a
// classifier with 3 degrees of noise, a judge with noise sd 1, m = 0.1, 2000 one-step episodes.
MonteCarloLearner<double> trained_all_round(CostHandling handling) {
  activesense::test::GripWorld world;
  world.rating_noise = 1.0;
  world.pose_noise_rad = deg_to_rad(3.0);
  LearnerParameters<double> parameters;
  parameters.cost = world.cost;
  parameters.cost_handling = handling;
  parameters.kernel.width_rad = deg_to_rad(10.0);
  MonteCarloLearner<double> learner(parameters);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);
  for (int i = 0; i < 2000; ++i) learner.add_episode({world.trial(angle(rng), rng)});
  return learner;
}

double planned_grip_from(const GripPolicy<double>& policy, double pose_deg) {
  const auto decision = policy.decide({0, deg_to_rad(pose_deg)});
  REQUIRE(decision.ok());
  return rad_to_deg(activesense::core::wrap_two_pi(deg_to_rad(pose_deg) + decision.action_rad));
}

}  // namespace

TEST_CASE("policy: the default grips from the closer of the two equally good sides", "[grip][policy]") {
  REQUIRE(LearnerParameters<double>{}.cost_handling == CostHandling::decoupled);
  const auto policy = trained_all_round(LearnerParameters<double>{}.cost_handling).policy();
  std::vector<double> poses{38.0, 140.0, 250.0, 320.0};
  // A sweep, leaving out 15 degrees around 0 and 180, where the two sides are equally far.
  for (int p = 15; p < 360; p += 10) {
    if (std::abs(p - 180) >= 15 && p <= 345) poses.push_back(p);
  }
  for (double pose : poses) {
    const double closer = std::abs(circular_difference(deg_to_rad(90.0), deg_to_rad(pose))) <
                                  std::abs(circular_difference(deg_to_rad(270.0), deg_to_rad(pose)))
                              ? 90.0
                              : 270.0;
    const double grip = planned_grip_from(policy, pose);
    INFO("pose " << pose << " deg: planned grip " << grip << " deg, closer side " << closer);
    CHECK(std::abs(grip - closer) < 5.0);
  }
}

TEST_CASE("policy: the cost in the returns plans one grip angle from every pose", "[grip][policy]") {
  // The literal reading (docs/grip.md): Q^ is a function of the resulting pose alone, so the
  // argmax over the action lands on the same resulting pose whatever the classified pose.
  const auto policy = trained_all_round(CostHandling::in_returns).policy();
  const double from_38 = planned_grip_from(policy, 38.0);
  for (double pose : {140.0, 250.0, 320.0}) {
    INFO("pose " << pose << " deg");
    CHECK(std::abs(planned_grip_from(policy, pose) - from_38) < 0.01);
  }
}

TEST_CASE("policy: rotating every pose by a constant rotates nothing else", "[grip][policy]") {
  activesense::test::GripWorld world;
  world.rating_noise = 1.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);
  std::vector<activesense::grip::GripStep<double>> steps;
  for (int i = 0; i < 400; ++i) steps.push_back(world.trial(angle(rng), rng));
  const double shift = deg_to_rad(200.0);
  MonteCarloLearner<double> a, b;
  for (auto step : steps) {
    a.add_episode({step});
    step.pose_rad += shift;
    b.add_episode({step});
  }
  const auto pa = a.policy(), pb = b.policy();
  for (int i = 0; i < 36; ++i) {
    const double pose = deg_to_rad(10.0 * i);
    const auto da = pa.decide({0, pose});
    const auto db = pb.decide({0, pose + shift});
    REQUIRE(da.ok());
    REQUIRE(db.ok());
    REQUIRE(std::abs(circular_difference(da.action_rad, db.action_rad)) < 1e-6);
    REQUIRE(da.value == Approx(db.value).epsilon(1e-9));
  }
}

TEMPLATE_TEST_CASE("policy: ties go to the smaller movement", "[grip][policy]", float, double) {
  using S = TestType;
  // Two equal, symmetric peaks of the pose value, at 50 and 290 degrees: ratings sampled every
  // degree. From pose 0 they are moves of 50 and of 70 degrees (the latter the other way round);
  // from pose 123 of 73 (the other way) and of 167. In float the two peaks' values differ by
  // rounding (about 1e-6), which the tie tolerance must cover.
  std::vector<activesense::grip::ThetaSample<S>> samples;
  for (int i = 0; i < 360; ++i) {
    const double d = std::min(std::abs(i - 50), std::abs(i - 290));
    samples.push_back({0, deg_to_rad(S(i)), S(5.0 * std::exp(-d * d / 200.0))});
  }
  const KernelRegression<S> regression(samples, {});
  const GripPolicy<S> policy(ActionValueFunction<S>(regression, MovementCost<S>{S(0), S(10)}, CostHandling::in_returns));
  for (const auto& [pose_deg, action_deg] : {std::pair{0.0, 50.0}, std::pair{123.0, 287.0}}) {
    INFO("pose " << pose_deg << " degrees");
    const auto d = policy.decide({0, deg_to_rad(S(pose_deg))});
    REQUIRE(d.ok());
    CHECK(double(rad_to_deg(d.action_rad)) == Approx(action_deg).margin(std::is_same_v<S, float> ? 1e-2 : 1e-3));
    CHECK(d.value == Approx(regression.evaluate(0, deg_to_rad(S(50))).value));
  }
}

TEST_CASE("policy: values near the largest double decide as their rescaled originals", "[grip][policy]") {
  // One peak at 100 degrees; the same ratings times 2^1000, whose plain kernel sums overflow.
  std::vector<activesense::grip::ThetaSample<double>> plain, huge;
  for (int i = 0; i < 360; ++i) {
    const double d = std::abs(i - 100);
    plain.push_back({0, deg_to_rad(double(i)), 5.0 * std::exp(-d * d / 800.0)});
    huge.push_back({0, deg_to_rad(double(i)), std::ldexp(plain.back().value, 1000)});
  }
  const auto policy_of = [](const std::vector<activesense::grip::ThetaSample<double>>& samples) {
    return GripPolicy<double>(ActionValueFunction<double>(KernelRegression<double>(samples, {}),
                                                          MovementCost<double>{0.0, 10.0}, CostHandling::in_returns));
  };
  const auto plain_policy = policy_of(plain), huge_policy = policy_of(huge);
  for (double pose_deg : {0.0, 37.5, 200.0}) {
    INFO("pose " << pose_deg << " degrees");
    const auto a = plain_policy.decide({0, deg_to_rad(pose_deg)});
    const auto b = huge_policy.decide({0, deg_to_rad(pose_deg)});
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(b.action_rad == a.action_rad);
    CHECK(b.value == std::ldexp(a.value, 1000));
  }
  // At the largest double itself, where an interpolation's overshoot would overflow.
  std::vector<activesense::grip::ThetaSample<double>> top;
  for (int i = 0; i < 360; ++i) {
    const double d = std::abs(i - 100);
    top.push_back({0, deg_to_rad(double(i)), std::numeric_limits<double>::max() * (0.5 + 0.5 * std::exp(-d * d / 800.0))});
  }
  const auto top_policy = policy_of(top);
  for (double pose_deg : {0.0, 37.5, 200.0}) {
    const auto d = top_policy.decide({0, deg_to_rad(pose_deg)});
    REQUIRE(d.ok());
    CHECK(std::isfinite(d.value));
    CHECK(std::abs(rad_to_deg(circular_difference(deg_to_rad(pose_deg) + d.action_rad, deg_to_rad(100.0)))) < 1.0);
  }
}

TEST_CASE("policy: unknown classes, unsupported states and NaN are statuses", "[grip][policy]") {
  activesense::grip::KernelParameters<double> narrow;
  narrow.width_rad = deg_to_rad(0.05);  // narrower than the grid: most grid points lack support
  // One sample halfway between two 0.5-degree grid points: 0.25 degrees from both, beyond the
  // kernel's reach of 0.05 * sqrt(-ln 1e-8) = 0.21 degrees.
  const KernelRegression<double> regression({{0, deg_to_rad(57.25), 5.0}}, narrow);
  const GripPolicy<double> policy(
      ActionValueFunction<double>(regression, MovementCost<double>{}, CostHandling::decoupled));
  CHECK(policy.decide({3, 0.0}).status == DecisionStatus::no_samples);
  CHECK(policy.decide({0, 0.0}).status == DecisionStatus::no_support);
  CHECK(policy.decide({0, std::numeric_limits<double>::quiet_NaN()}).status == DecisionStatus::not_finite);
  const GripPolicy<double> empty(ActionValueFunction<double>(KernelRegression<double>({}, {}), {}, CostHandling::in_returns));
  CHECK(empty.decide({0, 0.0}).status == DecisionStatus::no_samples);
  activesense::grip::PolicyParameters<double> coarse;
  coarse.grid_points = 100;
  CHECK_THROWS_AS(GripPolicy<double>(policy.q(), coarse), activesense::core::InvalidArgument);
}

TEST_CASE("policy: the fast decision equals a brute-force search of the exact Q^", "[grip][policy][slow]") {
  activesense::test::GripWorld world;
  world.rating_noise = 1.0;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> angle(0.0, activesense::core::two_pi<double>);
  for (auto handling : {CostHandling::in_returns, CostHandling::decoupled}) {
    LearnerParameters<double> p;
    p.cost_handling = handling;
    MonteCarloLearner<double> learner(p);
    for (int i = 0; i < 2000; ++i) learner.add_episode({world.trial(angle(rng), rng)});
    const auto policy = learner.policy();
    const auto q = learner.action_value();
    for (int trial = 0; trial < 40; ++trial) {
      const GripState<double> s{0, angle(rng)};
      const auto d = policy.decide(s);
      REQUIRE(d.ok());
      double best = -1e300;
      for (int i = 0; i < 36000; ++i) {
        const auto e = q(s, deg_to_rad(0.01 * i));
        if (e.ok()) best = std::max(best, e.value);
      }
      const auto at_decision = q(s, d.action_rad);
      REQUIRE(at_decision.ok());
      // Ratings span 0..10; the interpolated value and the reached value are within 1e-4 of it.
      REQUIRE(std::abs(d.value - at_decision.value) < 1e-4);
      REQUIRE(at_decision.value >= best - 1e-4);
    }
  }
}
