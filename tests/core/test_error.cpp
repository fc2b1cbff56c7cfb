#include "activesense/core/error.hpp"

#include <stdexcept>

#include <catch2/catch.hpp>

using activesense::core::ParseError;

TEST_CASE("ParseError names the file, the line and the reason", "[core][error]") {
  const ParseError error("samples.txt", 12, "expected 4 fields, got 3");
  CHECK(std::string(error.what()) == "samples.txt:12: expected 4 fields, got 3");
  CHECK(error.file() == "samples.txt");
  CHECK(error.line() == 12);
  CHECK(error.reason() == "expected 4 fields, got 3");
  // Callers that do not know the library's types still catch it.
  CHECK_THROWS_AS(throw error, std::runtime_error);
}
