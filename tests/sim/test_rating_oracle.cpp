// The judge of the grip training: the ideal oracle follows the true grip angle error; the
// default judge is noisy, biased per session and sometimes wrong; the grip learner still learns
// from it, and does not from a judge whose every rating is wrong.
#include <catch2/catch.hpp>

#include <algorithm>

#include "activesense/grip/trial_learning.hpp"
#include "activesense/sim/rating_oracle.hpp"

namespace as = activesense;

namespace test_rating_oracle {

as::sim::WorldParameters still_world() {
  as::sim::WorldParameters p;
  p.render.noise_sd = 0.0;
  p.robot_start = {-1.0, 0.0, 0.0};
  return p;
}

// One training session of `trials` random moves from random poses, rated by a judge with
// `judge`; returns the 90th percentile of the learned policy's grip angle error over poses
// 0..355 degrees, in degrees.
double learned_error_p90_deg(const as::sim::RatingOracleParameters& judge, std::uint64_t seed, int trials) {
  std::mt19937_64 rng(seed);
  const as::sim::RatingOracle oracle(judge, rng);
  const std::vector<double> grips = {as::core::deg_to_rad(90.0), as::core::deg_to_rad(270.0)};
  const auto grip_error = [&](double pose_rad) {
    double best = as::core::pi<double>;
    for (const double g : grips) {
      const double e = as::core::circular_difference(pose_rad, g);
      if (std::abs(e) < std::abs(best)) best = e;
    }
    return best;
  };
  std::uniform_real_distribution<double> circle(0.0, as::core::two_pi<double>);
  std::vector<as::grip::GripStep<double>> steps;
  for (int i = 0; i < trials; ++i) {
    const double pose = circle(rng), action = circle(rng);
    steps.push_back({0, pose, action, double(oracle.rate_error(grip_error(pose + action), rng))});
  }
  const auto policy = as::grip::learn_from_trials(steps).policy();
  std::vector<double> errors;
  for (int deg = 0; deg < 360; deg += 5) {
    const double pose = as::core::deg_to_rad(double(deg));
    const auto decision = policy.decide({0, pose});
    errors.push_back(decision.ok() ? std::abs(as::core::rad_to_deg(grip_error(pose + decision.action_rad))) : 180.0);
  }
  std::sort(errors.begin(), errors.end());
  return errors[std::size_t(0.9 * double(errors.size() - 1))];
}

}  // namespace test_rating_oracle

using namespace test_rating_oracle;

TEST_CASE("rating oracle: the ideal judge follows the true grip angle error, a noisy one varies") {
  as::sim::WorldParameters p = still_world();
  std::mt19937_64 rng(1);
  const as::sim::RatingOracle exact(as::sim::RatingOracleParameters::ideal(), rng);
  for (const double deg : {90.0, 100.0, 130.0, 180.0}) {
    p.object_pose.yaw_rad = as::core::deg_to_rad(deg);
    as::sim::World world(p);
    const double e = deg - 90.0;
    CHECK(exact.rate(world, rng) == std::lround(10.0 * std::exp(-0.5 * (e / 25.0) * (e / 25.0))));
  }
  as::sim::RatingOracleParameters noisy_parameters = as::sim::RatingOracleParameters::ideal();
  noisy_parameters.noise_sd = 1.5;
  const as::sim::RatingOracle noisy(noisy_parameters, rng);
  int differ = 0;
  const int reference = exact.rate_error(as::core::deg_to_rad(20.0), rng);
  for (int i = 0; i < 100; ++i) {
    const int r = noisy.rate_error(as::core::deg_to_rad(20.0), rng);
    CHECK((r >= 0 && r <= 10));
    differ += r != reference;
  }
  CHECK(differ > 20);
}

TEST_CASE("rating oracle: a session's biases are drawn once, wrong ratings come at the set rate") {
  as::sim::RatingOracleParameters parameters;
  std::vector<double> rating_bias, angle_bias;
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const as::sim::RatingOracle judge(parameters, rng);
    rating_bias.push_back(judge.rating_bias());
    angle_bias.push_back(judge.angle_bias_rad());
  }
  const auto sd = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x * x / double(v.size());
    return std::sqrt(s);
  };
  // 1000 draws: the root mean square within 10 % (4.5 of its standard errors).
  CHECK(sd(rating_bias) == Approx(parameters.rating_bias_sd).epsilon(0.1));
  CHECK(sd(angle_bias) == Approx(parameters.angle_bias_sd_rad).epsilon(0.1));
  // Only wrong ratings, noise and biases off: a perfect grip rated 10 about 1 time in 11.
  as::sim::RatingOracleParameters wrong = as::sim::RatingOracleParameters::ideal();
  wrong.wrong_rating_probability = 1.0;
  const as::sim::RatingOracle random(wrong, rng);
  int tens = 0;
  for (int i = 0; i < 1100; ++i) tens += random.rate_error(0.0, rng) == 10;
  CHECK(tens > 100 - 40);  // binomial(1100, 1/11): sd 9.5
  CHECK(tens < 100 + 40);
  CHECK_THROWS_WITH(random.rate_error(std::nan(""), rng), Catch::Contains("grip_angle_error_rad"));
  wrong.wrong_rating_probability = 1.5;
  CHECK_THROWS_WITH(as::sim::RatingOracle(wrong, rng), Catch::Contains("wrong_rating_probability"));
}

TEST_CASE("rating oracle: the grip learner learns from the unstable judge, not from a random one") {
  // 30 trials per session as the examples train; 8 sessions.
  std::vector<double> ideal, unstable, random;
  as::sim::RatingOracleParameters random_judge = as::sim::RatingOracleParameters::ideal();
  random_judge.wrong_rating_probability = 1.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    ideal.push_back(learned_error_p90_deg(as::sim::RatingOracleParameters::ideal(), seed, 30));
    unstable.push_back(learned_error_p90_deg(as::sim::RatingOracleParameters{}, seed, 30));
    random.push_back(learned_error_p90_deg(random_judge, seed, 30));
  }
  std::sort(ideal.begin(), ideal.end());
  std::sort(unstable.begin(), unstable.end());
  std::sort(random.begin(), random.end());
  std::printf("learned grip error p90 over poses, median over 8 sessions: ideal %.1f, unstable %.1f, random %.1f deg\n",
              ideal[4], unstable[4], random[4]);
  // The grip accepts 20 degrees: learned within it from the unstable judge, not from a random one.
  CHECK(unstable[4] < 20.0);
  CHECK(random[4] > 20.0);
}
