#pragma once
/// \file
/// Saving and loading a grip learner: its parameters and its whole training log, in a
/// versioned, line-oriented text format. Loading replays the log, so the learned values are
/// recomputed exactly. A malformed or truncated file is rejected with core::ParseError (file,
/// line, reason), and nothing is loaded.
///
/// Format, version 1 (one record per line; '#' starts a comment line; angles in radians):
///
///     activesense-grip-samples 1
///     discount <gamma>
///     cost_weight <m>
///     max_reward <MAX>
///     cost_handling in_returns|decoupled
///     kernel_width_rad <D>
///     weight_floor <eps>
///     step <episode> <class> <pose_rad> <action_rad> <rating>     (any number; episodes
///                                                                  numbered 0, 1, ... in order)
///     end <number of steps>
///
/// The closing `end` line with the step count is what tells a complete file from a truncated
/// one.

#include <cmath>
#include <cstddef>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "activesense/core/error.hpp"
#include "activesense/grip/monte_carlo.hpp"

namespace activesense::grip {

/// Writes the learner to `path`. Throws core::ParseError (line 0) when the file cannot be
/// written.
template <typename Scalar>
void save_learner(const MonteCarloLearner<Scalar>& learner, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw core::ParseError(path, 0, "cannot open for writing");
  out << std::setprecision(std::numeric_limits<Scalar>::max_digits10);
  const auto& p = learner.parameters();
  out << "activesense-grip-samples 1\n"
      << "discount " << p.discount << "\n"
      << "cost_weight " << p.cost.weight << "\n"
      << "max_reward " << p.cost.max_reward << "\n"
      << "cost_handling " << to_string(p.cost_handling) << "\n"
      << "kernel_width_rad " << p.kernel.width_rad << "\n"
      << "weight_floor " << p.kernel.weight_floor << "\n";
  std::size_t steps = 0;
  for (std::size_t e = 0; e < learner.episodes().size(); ++e) {
    for (const auto& s : learner.episodes()[e]) {
      out << "step " << e << " " << s.object_class << " " << s.pose_rad << " " << s.action_rad << " " << s.rating << "\n";
      ++steps;
    }
  }
  out << "end " << steps << "\n";
  if (!out) throw core::ParseError(path, 0, "write failed");
}

/// Reads a learner written by save_learner(). Throws core::ParseError naming the file, the line
/// and the reason for anything malformed, truncated or out of range.
template <typename Scalar>
MonteCarloLearner<Scalar> load_learner(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::ParseError(path, 0, "cannot open for reading");
  std::string line;
  std::size_t number = 0;
  const auto fail = [&](const std::string& reason) { throw core::ParseError(path, number, reason); };
  const auto next_record = [&]() -> bool {
    while (std::getline(in, line)) {
      ++number;
      if (!line.empty() && line[0] != '#') return true;
    }
    return false;
  };
  // Reads `key value` with the expected key; the value must be a finite number.
  const auto header = [&](const char* key) {
    if (!next_record()) fail(std::string("file ends before '") + key + "'");
    std::istringstream fields(line);
    std::string name, rest;
    Scalar value{};
    if (!(fields >> name) || name != key) fail(std::string("expected '") + key + "'");
    if (!(fields >> value) || !std::isfinite(value) || (fields >> rest)) fail(std::string("bad value for '") + key + "'");
    return value;
  };

  if (!next_record() || line != "activesense-grip-samples 1") fail("not an ActiveSense grip sample file, version 1");
  LearnerParameters<Scalar> p;
  p.discount = header("discount");
  p.cost.weight = header("cost_weight");
  p.cost.max_reward = header("max_reward");
  if (!next_record()) fail("file ends before 'cost_handling'");
  if (line == "cost_handling in_returns") {
    p.cost_handling = CostHandling::in_returns;
  } else if (line == "cost_handling decoupled") {
    p.cost_handling = CostHandling::decoupled;
  } else {
    fail("expected 'cost_handling in_returns' or 'cost_handling decoupled'");
  }
  p.kernel.width_rad = header("kernel_width_rad");
  p.kernel.weight_floor = header("weight_floor");
  std::unique_ptr<MonteCarloLearner<Scalar>> learner;
  try {
    learner = std::make_unique<MonteCarloLearner<Scalar>>(p);
  } catch (const core::InvalidArgument& error) {
    fail(error.what());
  }

  std::vector<GripStep<Scalar>> episode;
  long current = -1;
  std::size_t steps = 0;
  const auto flush = [&]() {
    if (episode.empty()) return;
    try {
      learner->add_episode(episode);
    } catch (const core::InvalidArgument& error) {
      fail(error.what());
    }
    episode.clear();
  };
  while (true) {
    if (!next_record()) fail("file ends without the 'end' record (truncated?)");
    std::istringstream fields(line);
    std::string kind, rest;
    fields >> kind;
    if (kind == "end") {
      std::size_t declared = 0;
      if (!(fields >> declared) || (fields >> rest)) fail("bad 'end' record");
      if (declared != steps) fail("'end' declares " + std::to_string(declared) + " steps, the file has " + std::to_string(steps));
      flush();
      break;
    }
    if (kind != "step") fail("expected 'step' or 'end', got '" + kind + "'");
    long id = 0;
    GripStep<Scalar> s;
    if (!(fields >> id >> s.object_class >> s.pose_rad >> s.action_rad >> s.rating) || (fields >> rest)) {
      fail("a step needs: episode class pose_rad action_rad rating");
    }
    if (id != current) {
      if (id != current + 1) fail("episode " + std::to_string(id) + " out of order (expected " + std::to_string(current + 1) + ")");
      flush();
      current = id;
    }
    episode.push_back(s);
    ++steps;
  }
  if (next_record()) fail("data after the 'end' record");
  return std::move(*learner);
}

}  // namespace activesense::grip
