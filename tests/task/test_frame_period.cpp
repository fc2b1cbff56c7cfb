// The measured frame period: the median of the last intervals, robust to one pause.
#include <catch2/catch.hpp>

#include "activesense/task/frame_period.hpp"

namespace as = activesense;
using namespace std::chrono_literals;

TEST_CASE("frame period: none before two frames, then the median of the last intervals") {
  as::task::FramePeriod period(5);
  CHECK_FALSE(period.period());
  as::core::Stamp t = as::core::Stamp::from_seconds(10.0);
  period.add(t);
  CHECK_FALSE(period.period());
  for (int i = 0; i < 5; ++i) period.add(t = t + 40ms);
  REQUIRE(period.period());
  CHECK(*period.period() == 40ms);
  // A pause of 70 s (a judge rating a trial) is one interval among five: the median stays.
  period.add(t = t + 70s);
  CHECK(*period.period() == 40ms);
  // The robot's rate changes (the paper's 6 estimates per second): the median follows once the
  // longer intervals (the pause among them) are the majority of the window.
  period.add(t = t + 166ms);
  CHECK(*period.period() == 40ms);
  period.add(t = t + 166ms);
  CHECK(*period.period() == 166ms);
}

TEST_CASE("frame period: a repeated or earlier stamp is ignored") {
  as::task::FramePeriod period;
  const as::core::Stamp t = as::core::Stamp::from_seconds(1.0);
  period.add(t);
  period.add(t);
  period.add(t - 10ms);
  CHECK_FALSE(period.period());
  period.add(t + 100ms);
  CHECK(*period.period() == 100ms);
}

TEST_CASE("frame period: a window below one is refused") {
  CHECK_THROWS_AS(as::task::FramePeriod(0), as::core::InvalidArgument);
}
