#pragma once
/// \file
/// The library's exception types. Exceptions are for misuse at construction or configuration
/// time only (docs/architecture.md, "Conventions": errors in two tiers); outcomes in the per-frame loop are status
/// values.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace activesense::core {

/// A parameter or argument outside its documented domain (wrong size, non-finite, out of
/// range). The message names the parameter and the value it had.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A file that could not be read or that is malformed. Carries the file and the 1-based line
/// where reading stopped (0 when the file could not be opened at all) and the reason.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::size_t line, const std::string& reason)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + reason),
        file_(std::move(file)),
        line_(line),
        reason_(reason) {}

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

}  // namespace activesense::core
