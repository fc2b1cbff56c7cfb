// The training session: its trials, its outcomes, its exploration.
#include <catch2/catch.hpp>

#include "activesense/task/training_session.hpp"

namespace as = activesense;
using as::task::TrialOutcome;

TEST_CASE("training session: rated trials become steps until the count, then complete") {
  int asked = 0;
  as::task::TrainingSession session(3, [&]() -> std::optional<int> { return ++asked * 2; }, 5);
  const double a1 = session.explore();
  CHECK(session.rate(1, 0.5) == TrialOutcome::next_trial);
  session.explore();
  CHECK(session.rate(1, 1.5) == TrialOutcome::next_trial);
  session.explore();
  CHECK(session.rate(2, 2.5) == TrialOutcome::complete);
  REQUIRE(session.steps().size() == 3);
  CHECK(session.steps()[0].action_rad == a1);
  CHECK(session.steps()[0].pose_rad == 0.5);
  CHECK(session.steps()[2].object_class == 2);
  CHECK(session.steps()[2].rating == 6.0);
  CHECK(asked == 3);
}

TEST_CASE("training session: a judge without a rating stops it, keeping the trials so far") {
  int asked = 0;
  as::task::TrainingSession session(5, [&]() -> std::optional<int> {
    if (++asked == 2) return std::nullopt;
    return 7;
  }, 1);
  session.explore();
  CHECK(session.rate(1, 0.0) == TrialOutcome::next_trial);
  session.explore();
  CHECK(session.rate(1, 0.0) == TrialOutcome::stopped);
  CHECK(session.steps().size() == 1);
}

TEST_CASE("training session: the exploration is uniform on the circle and the same for a seed") {
  const as::task::Judge judge = []() -> std::optional<int> { return 0; };
  as::task::TrainingSession a(1, judge, 42), b(1, judge, 42), c(1, judge, 43);
  std::array<int, 8> bins{};
  bool differs = false;
  for (int i = 0; i < 8000; ++i) {
    const double x = a.explore();
    CHECK(x == b.explore());
    differs = differs || x != c.explore();
    REQUIRE(x >= 0.0);
    REQUIRE(x < as::core::two_pi<double>);
    ++bins[std::size_t(x / (as::core::two_pi<double> / 8))];
  }
  CHECK(differs);
  // 1000 expected per bin, sd about 30: every bin within 5 sd.
  for (const int n : bins) CHECK(std::abs(n - 1000) < 150);
}

TEST_CASE("training session: no trials or no judge is refused") {
  CHECK_THROWS_AS(as::task::TrainingSession(0, []() -> std::optional<int> { return 1; }, 1), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::task::TrainingSession(2, as::task::Judge{}, 1), as::core::InvalidArgument);
}
