// The grip sample file (grip/sample_file.hpp): only ParseError leaves load_learner(); a learner
// that loads has finite mean returns over pairs visited at least once, with poses and actions
// wrapped into [0, 2 pi), and its Q^ and its policy's decision are finite (or report why not).
#include <cmath>
#include <optional>

#include "activesense/core/angles.hpp"
#include "activesense/grip/sample_file.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("samples.txt", data, size);
  std::optional<as::grip::MonteCarloLearner<double>> learner;
  if (!as::fuzz::loads([&] { learner.emplace(as::grip::load_learner<double>(file)); })) return 0;
  const auto values = learner->state_action_values();
  for (const auto& v : values) {
    ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(v.mean_return));
    ACTIVESENSE_FUZZ_REQUIRE(v.count >= 1);
    ACTIVESENSE_FUZZ_REQUIRE(v.pose_rad >= 0.0 && v.pose_rad < as::core::two_pi<double>);
    ACTIVESENSE_FUZZ_REQUIRE(v.action_rad >= 0.0 && v.action_rad < as::core::two_pi<double>);
  }
  if (values.empty() || values.size() > 256) return 0;
  const auto q = learner->action_value();
  for (int k = 0; k < 16; ++k) {
    const auto e = q({values.front().object_class, values.front().pose_rad}, as::core::two_pi<double> * k / 16.0);
    ACTIVESENSE_FUZZ_REQUIRE(e.status != as::grip::EvaluationStatus::ok || std::isfinite(e.value));
  }
  const auto decision = learner->policy().decide({values.front().object_class, values.front().pose_rad});
  ACTIVESENSE_FUZZ_REQUIRE(!decision.ok() || (std::isfinite(decision.value) && std::isfinite(decision.action_rad)));
  return 0;
}
