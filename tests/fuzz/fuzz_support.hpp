#pragma once
// What every fuzz target shares: the input written to a file of this process, the check that
// only a loader's documented exception leaves it, and properties that abort the process (so that
// libFuzzer reports and keeps the input) when what loaded is not usable.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include <unistd.h>

#include "activesense/core/error.hpp"

namespace activesense::fuzz {

/// Aborts with the property and its place when `ok` is false.
inline void require(bool ok, const char* property, const char* file, int line) {
  if (!ok) {
    std::fprintf(stderr, "fuzz property violated at %s:%d: %s\n", file, line, property);
    std::abort();
  }
}
#define ACTIVESENSE_FUZZ_REQUIRE(ok) ::activesense::fuzz::require((ok), #ok, __FILE__, __LINE__)

/// `bytes` written to `name` in the temporary folder, one file per process, removed at exit.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  struct Removed {
    std::string file;
    ~Removed() { std::remove(file.c_str()); }
  };
  static const Removed input{"/tmp/activesense_fuzz_" + std::to_string(::getpid()) + "_" + name};
  std::ofstream(input.file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                      std::streamsize(size));
  return input.file;
}

/// Runs load(); a core::ParseError is the documented failure, any other exception aborts.
template <typename Load>
bool loads(Load&& load) {
  try {
    load();
    return true;
  } catch (const core::ParseError&) {
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: an undocumented exception left the loader: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: a non-standard exception left the loader\n");
    std::abort();
  }
}

/// Runs replay() on what loaded: any exception aborts, naming `what` (replaying a loaded input
/// reports its failures as statuses, never by throwing).
template <typename Replay>
void replays_without_throwing(const char* what, Replay&& replay) {
  try {
    replay();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replaying an accepted %s threw: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace activesense::fuzz

