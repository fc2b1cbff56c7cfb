#include "activesense/core/file_storage.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

using activesense::core::ParseError;
using activesense::core::read_file_storage;
using activesense::core::read_yaml_file;

namespace {

std::string written(const std::string& name, const std::string& text) {
  const std::string file = (std::filesystem::temp_directory_path() / ("activesense_storage_" + name)).string();
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// The value of key "a" read through read_file_storage, or the ParseError's message.
std::string read_a(const std::string& name, const std::string& text) {
  try {
    return read_file_storage(written(name, text), [](const cv::FileStorage& fs) {
      return std::to_string(int(fs["a"]));
    });
  } catch (const ParseError& e) {
    return e.what();
  }
}

}  // namespace

TEST_CASE("FileStorage files OpenCV's parser would never return from are refused, naming the line",
          "[core][file_storage]") {
  // Each of these made OpenCV 4.6's YAML parser loop for ever (found by fuzzing the loaders).
  CHECK_THAT(read_a("marker.yml", "%YAML:1.0\n---%YAML:1.0\n\nfo---\nforrma"),
             Catch::Contains(":2") && Catch::Contains("must stand alone"));
  CHECK_THAT(read_a("dedent.yml", "%YAML:1.0\n  b: 6\n c:\n - 1\n"),
             Catch::Contains(":3") && Catch::Contains("indented less than the document's first line (2 spaces)"));
  CHECK_THAT(read_a("dedent_root.yml", "%YAML:1.0\n b: 6\nc:\n-\n"), Catch::Contains(":3"));
  CHECK_THAT(read_a("dedent_tab.yml", "%YAML:1.0\n  b: 6\n\tc:\n\t- 1\n"), Catch::Contains(":3"));
  CHECK_THAT(read_a("document_end.yml", "%YAML:1.0\n---\nformat: a\n...--...ctA\n-se-"),
             Catch::Contains(":4") && Catch::Contains("'...' must stand alone"));
  CHECK_THAT(read_a("nul.yml", std::string("%YAML:1.0\na: 1\nformat: a\0\0s:\n   -\n", 34)),
             Catch::Contains(":3") && Catch::Contains("NUL byte"));
  CHECK_THAT(read_a("nul.json", std::string("{\n  \"a\": 1\0\n}\n", 14)), Catch::Contains(":2") && Catch::Contains("NUL byte"));
  CHECK_THAT(read_a("after_end.yml", "%YAML:1.0\na: 1\n...\n-\n"),
             Catch::Contains(":4") && Catch::Contains("follows the document end marker '...' of line 3"));
  // The indentation rule counts from the document's first line, after the marker.
  CHECK(read_a("indented_document.yml", "%YAML:1.0\n---\n  a: 2\n  b: 6\n") == "2");
  CHECK_THAT(read_a("second_document.yml", "%YAML:1.0\n---\n -L:1.0\n---\n -\n"),
             Catch::Contains(":4") && Catch::Contains("starts a second document"));
  CHECK_THAT(read_a("second_document_implicit.yml", "%YAML:1.0\na: 1\n---\nb: 2\n"), Catch::Contains(":3"));
  CHECK_THAT(read_a("second_document_after_end.yml", "%YAML:1.0\na: 1\n...\n---\nb: 2\n"),
             Catch::Contains(":4") && Catch::Contains("starts a second document"));
}

TEST_CASE("FileStorage files as OpenCV and people write them pass the checks", "[core][file_storage]") {
  CHECK(read_a("plain.yml", "%YAML:1.0\na: 3\nb:\n  - 1\n  - 2\n") == "3");
  CHECK(read_a("marker_comment.yml", "%YAML:1.0\n--- # the lens\na: 4\n") == "4");
  CHECK(read_a("document_end.yml", "%YAML:1.0\n---\na: 9\n...\n# the end\n") == "9");
  CHECK(read_a("comments.yml", "%YAML:1.0\n# a comment\n  # an indented comment\na: 5\n\n   \nc: [1,\n  2]\n") == "5");
  CHECK(read_a("indented_root.yml", "%YAML:1.0\n  a: 6\n  b: 7\n") == "6");
  // A UTF-8 byte order mark: OpenCV 4.6 refuses it in a file (a ParseError, not a hang);
  // read_yaml_file strips it. Tabs OpenCV refuses in YAML, also before a comment.
  CHECK_THAT(read_a("bom.yml", "\xEF\xBB\xBF%YAML:1.0\n---\na: 10\n"), Catch::Contains("malformed"));
  CHECK(read_yaml_file(written("bom_text.yml", "\xEF\xBB\xBF" "a: 11\n"),
                       [](const cv::FileStorage& fs) { return int(fs["a"]); }) == 11);
  CHECK_THAT(read_a("tab_comment.yml", "%YAML:1.0\n---\na: 10\n\t# a comment\n"), Catch::Contains("Tabs"));
  // JSON has no indentation rule.
  CHECK(read_a("dedent.json", "{\n    \"b\": 1,\n  \"a\": 7\n}\n") == "7");
  // A file OpenCV writes.
  const std::string file = written("opencv.yml", "");
  {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    fs << "a" << 8 << "m" << cv::Mat::eye(3, 3, CV_64F) << "s" << "[" << 1 << 2 << "]";
  }
  CHECK(read_file_storage(file, [](const cv::FileStorage& fs) { return int(fs["a"]); }) == 8);
}

TEST_CASE("every exception of the parser becomes a ParseError naming the file", "[core][file_storage]") {
  CHECK_THROWS_AS(read_file_storage("/nonexistent/activesense.yml", [](const cv::FileStorage&) { return 0; }),
                  ParseError);
  // An unterminated flow sequence: OpenCV throws cv::Exception.
  CHECK_THAT(read_a("unterminated.yml", "%YAML:1.0\na: [1, 2\n"),
             Catch::Contains("activesense_storage_unterminated.yml") && Catch::Contains("malformed"));
  // What the reader throws: a ParseError passes unchanged, anything else is wrapped.
  const std::string file = written("throws.yml", "%YAML:1.0\na: 1\n");
  CHECK_THROWS_WITH(read_file_storage(file, [](const cv::FileStorage&) -> int { throw std::runtime_error("boom"); }),
                    Catch::Contains("malformed: boom"));
  CHECK_THROWS_WITH(read_file_storage(file, [&](const cv::FileStorage&) -> int { throw ParseError(file, 9, "mine"); }),
                    Catch::Contains(":9") && Catch::Contains("mine"));
}
