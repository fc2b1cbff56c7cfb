#include "activesense/grip/sample_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include <catch2/catch.hpp>

using activesense::core::ParseError;
using activesense::grip::CostHandling;
using activesense::grip::LearnerParameters;
using activesense::grip::load_learner;
using activesense::grip::MonteCarloLearner;
using activesense::grip::save_learner;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("activesense_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const std::string header =
    "activesense-grip-samples 1\ndiscount 0\ncost_weight 0.1\nmax_reward 10\ncost_handling in_returns\n"
    "kernel_width_rad 0.087\nweight_floor 1e-08\n";

}  // namespace

TEST_CASE("sample file: save and load round trip", "[grip][sample_file]") {
  LearnerParameters<double> p;
  p.discount = 0.3;
  p.cost = {0.25, 10.0};
  p.cost_handling = CostHandling::in_returns;  // not the default
  p.kernel.width_rad = 0.123456789;
  MonteCarloLearner<double> learner(p);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(0.0, 6.28), rating(0.0, 10.0);
  for (int e = 0; e < 50; ++e) {
    std::vector<activesense::grip::GripStep<double>> steps;
    for (int s = 0; s <= e % 3; ++s) steps.push_back({e % 2, angle(rng), angle(rng), rating(rng)});
    learner.add_episode(steps);
  }
  const std::string path = temp_path("roundtrip.txt");
  save_learner(learner, path);
  const auto loaded = load_learner<double>(path);
  std::remove(path.c_str());
  CHECK(loaded.parameters().discount == p.discount);
  CHECK(loaded.parameters().cost.weight == p.cost.weight);
  CHECK(loaded.parameters().cost_handling == CostHandling::in_returns);
  CHECK(loaded.parameters().kernel.width_rad == p.kernel.width_rad);
  REQUIRE(loaded.episodes().size() == learner.episodes().size());
  const auto a = learner.state_action_values(), b = loaded.state_action_values();
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].pose_rad == b[i].pose_rad);
    CHECK(a[i].action_rad == b[i].action_rad);
    CHECK(a[i].mean_return == b[i].mean_return);  // bit-identical: max_digits10 round trip
  }
}

TEST_CASE("sample file: malformed and truncated files are rejected with file, line and reason", "[grip][sample_file]") {
  const std::string path = temp_path("bad.txt");
  const auto rejects = [&](const std::string& text, std::size_t line, const std::string& reason) {
    write(path, text);
    try {
      (void)load_learner<double>(path);
      FAIL("accepted: " << text);
    } catch (const ParseError& error) {
      CHECK(error.file() == path);
      CHECK(error.line() == line);
      CHECK_THAT(error.reason(), Catch::Contains(reason));
    }
  };
  rejects("", 0, "not an ActiveSense grip sample file");
  rejects("activesense-grip-samples 2\n", 1, "version 1");
  rejects("activesense-grip-samples 1\ndiscount x\n", 2, "bad value for 'discount'");
  rejects("activesense-grip-samples 1\ncost_weight 0.1\n", 2, "expected 'discount'");
  rejects("activesense-grip-samples 1\ndiscount 2\ncost_weight 0.1\nmax_reward 10\ncost_handling in_returns\n"
          "kernel_width_rad 0.087\nweight_floor 1e-08\n", 7, "discount");
  rejects(header + "step 0 0 0.1 0.2 5\n", 8, "truncated");
  rejects(header + "step 0 0 0.1 0.2 5\nstep 0 0 0.1\nend 2\n", 9, "a step needs");
  rejects(header + "step 0 0 0.1 0.2 5\nstep 2 0 0.1 0.2 5\nend 2\n", 9, "out of order");
  rejects(header + "step 0 0 0.1 0.2 12\nend 1\n", 9, "rating");
  rejects(header + "step 0 0 0.1 0.2 5\nend 3\n", 9, "declares 3 steps");
  rejects(header + "step 0 0 0.1 0.2 5\nend 1\nstep 1 0 0.1 0.2 5\n", 10, "after the 'end'");
  rejects(header + "jump 0 0 0.1 0.2 5\nend 1\n", 8, "expected 'step' or 'end'");
  // Each return finite, their sum over one state-action pair infinite (issue #24): refused.
  const std::string huge_rewards =
      "activesense-grip-samples 1\ndiscount 0\ncost_weight 0\nmax_reward 1e308\ncost_handling in_returns\n"
      "kernel_width_rad 0.087\nweight_floor 1e-08\n";
  rejects(huge_rewards + "step 0 0 0.1 0.2 1e308\nstep 1 0 0.1 0.2 1e308\nend 2\n", 10, "sum of returns");
  std::remove(path.c_str());
  CHECK_THROWS_AS(load_learner<double>(temp_path("missing.txt")), ParseError);
}

TEST_CASE("sample file: comments and an empty log load", "[grip][sample_file]") {
  const std::string path = temp_path("empty.txt");
  write(path, "# written by hand\n" + header + "end 0\n");
  const auto learner = load_learner<double>(path);
  std::remove(path.c_str());
  CHECK(learner.episodes().empty());
  CHECK(learner.parameters().kernel.width_rad == 0.087);
}
