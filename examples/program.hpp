// What every program of examples/ shares: `--version`, and one meaning of its exit status:
// 0 success, 1 the run failed (the task failed, a device or a file could not be used), 2 a usage
// error (an unknown option, a value out of range; `--help` and `--version` end with 0).
#pragma once

#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "activesense/version.hpp"

namespace program {

inline constexpr int success = 0;
inline constexpr int run_failed = 1;
inline constexpr int usage_error = 2;

/// "ActiveSense 0.1.0".
inline std::string version_text() { return "ActiveSense " + activesense::version_string(); }

/// Adds `--version` and parses the command line: the status to end with (CLI11's message
/// printed) when the program should not go on, nothing otherwise.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  app.set_version_flag("--version", version_text());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? success : usage_error;
  }
  return std::nullopt;
}

/// run(), with any exception that leaves it (a file that cannot be read, a bad value) printed as
/// "<name>: <what>" and ended with run_failed instead of an abort.
template <typename Run>
int guarded(const char* name, Run&& run) {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return run_failed;
  }
}

}  // namespace program
