#pragma once
/// \file
/// The library's version, kept in this one place: CMake reads it from here.

#define ACTIVESENSE_VERSION_MAJOR 0
#define ACTIVESENSE_VERSION_MINOR 1
#define ACTIVESENSE_VERSION_PATCH 0

#include <string>

namespace activesense {

/// The version of the headers in use, as numbers (for run-time checks and reports).
struct Version {
  int major;
  int minor;
  int patch;
};

/// The version of the headers this translation unit was compiled with.
inline constexpr Version version{ACTIVESENSE_VERSION_MAJOR, ACTIVESENSE_VERSION_MINOR,
                                 ACTIVESENSE_VERSION_PATCH};

/// The same as text: "0.1.0".
inline std::string version_string() {
  return std::to_string(version.major) + "." + std::to_string(version.minor) + "." + std::to_string(version.patch);
}

}  // namespace activesense
