// The training session: its trials, its outcomes, its exploration.
#include <vector>

#include <catch2/catch.hpp>

#include "activesense/task/training_session.hpp"

namespace as = activesense;
using as::task::JudgeAnswer;
using as::task::TrialOutcome;

TEST_CASE("training session: rated trials become steps until the count, then complete") {
  int asked = 0;
  as::task::TrainingSession session(3, [&](int) { return JudgeAnswer::rated(++asked * 2); }, 5);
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
  as::task::TrainingSession session(5, [&](int) {
    if (++asked == 2) return JudgeAnswer::stopped();
    return JudgeAnswer::rated(7);
  }, 1);
  session.explore();
  CHECK(session.rate(1, 0.0) == TrialOutcome::next_trial);
  session.explore();
  CHECK(session.rate(1, 0.0) == TrialOutcome::stopped);
  CHECK(session.steps().size() == 1);
}

TEST_CASE("training session: the exploration is uniform on the circle and the same for a seed") {
  const as::task::Judge judge = [](int) { return JudgeAnswer::rated(0); };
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
  CHECK_THROWS_AS(as::task::TrainingSession(0, [](int) { return JudgeAnswer::rated(1); }, 1), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::task::TrainingSession(2, as::task::Judge{}, 1), as::core::InvalidArgument);
}

TEST_CASE("training session: a judge that has not answered yet is asked again for the same trial") {
  std::vector<int> asked_for;
  int calls = 0;
  as::task::TrainingSession session(2, [&](int trial) {
    asked_for.push_back(trial);
    return ++calls % 3 == 0 ? JudgeAnswer::rated(calls) : JudgeAnswer::pending();
  }, 3);
  const double first = session.explore();
  CHECK(session.rate(0, 0.1) == TrialOutcome::waiting);
  CHECK(session.rate(0, 0.1) == TrialOutcome::waiting);
  CHECK(session.steps().empty());
  CHECK(session.rate(0, 0.1) == TrialOutcome::next_trial);
  session.explore();
  CHECK(session.rate(0, 0.2) == TrialOutcome::waiting);
  CHECK(session.rate(0, 0.2) == TrialOutcome::waiting);
  CHECK(session.rate(0, 0.2) == TrialOutcome::complete);
  CHECK(asked_for == std::vector<int>{1, 1, 1, 2, 2, 2});
  REQUIRE(session.steps().size() == 2);
  CHECK(session.steps()[0].action_rad == first);
  CHECK(session.steps()[0].rating == 3.0);
  CHECK(session.steps()[1].rating == 6.0);
}

TEST_CASE("training session: a rating outside 0..10 is refused") {
  for (int bad : {-1, 11}) {
    as::task::TrainingSession session(1, [bad](int) { return JudgeAnswer::rated(bad); }, 3);
    session.explore();
    CHECK_THROWS_AS(session.rate(0, 0.0), as::core::InvalidArgument);
    CHECK(session.steps().empty());
  }
}
