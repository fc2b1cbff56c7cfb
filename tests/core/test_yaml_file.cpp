#include "activesense/core/yaml_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

using activesense::core::FileKey;
using activesense::core::FileMatrixElement;
using activesense::core::ParseError;
using activesense::core::read_yaml_file;
using activesense::core::yaml_number;

namespace {

std::string written(const std::string& name, const std::string& text) {
  const std::string file = (std::filesystem::temp_directory_path() / ("activesense_yaml_" + name)).string();
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// The integer at key "a", or the ParseError's message.
std::string read_a(const std::string& name, const std::string& text) {
  try {
    return read_yaml_file(written(name, text), [](const YAML::Node& root) {
      const std::string file = "f";
      return std::to_string(FileKey{file, ""}.integer(root, "a", -100, 100));
    });
  } catch (const ParseError& e) {
    return e.what();
  }
}

// What `read` makes of the YAML `text`, or the ParseError's message.
template <typename Read>
std::string with_key(const std::string& text, Read read) {
  const std::string file = written("key.yml", text);
  try {
    return read_yaml_file(file, [&](const YAML::Node& root) { return read(FileKey{file, ""}, root); });
  } catch (const ParseError& e) {
    return e.what();
  }
}

}  // namespace

TEST_CASE("YAML files on which OpenCV's parser never returned are read or refused, and return",
          "[core][yaml_file]") {
  // Each of these made OpenCV 4.6's YAML parser loop for ever (found by fuzzing the loaders,
  // docs/reliability.md); yaml-cpp returns on each.
  CHECK_THAT(read_a("marker.yml", "%YAML:1.0\n---%YAML:1.0\n\nfo---\nforrma"), Catch::Contains("'a' is missing"));
  CHECK_THAT(read_a("dedent.yml", "%YAML:1.0\n  b: 6\n c:\n - 1\n"), Catch::Contains(":3: starts a second document"));
  CHECK_THAT(read_a("document_end.yml", "%YAML:1.0\n---\nformat: a\n...--...ctA\n-se-"),
             Catch::Contains(":5: malformed"));
  CHECK_THAT(read_a("nul.yml", std::string("%YAML:1.0\na: 1\nformat: a\0\0s:\n   -\n", 34)),
             Catch::Contains("malformed"));
  CHECK_THAT(read_a("after_end.yml", "%YAML:1.0\na: 1\n...\n-\n"),
             Catch::Contains(":4") && Catch::Contains("starts a second document"));
  CHECK_THAT(read_a("second_document.yml", "%YAML:1.0\n---\n -L:1.0\n---\n -\n"),
             Catch::Contains(":4: starts a second document"));
  CHECK_THAT(read_a("second_document_implicit.yml", "a: 1\n---\nb: 2\n"),
             Catch::Contains(":2") && Catch::Contains("starts a second document: a file holds one"));
  // yaml-cpp 0.7's LoadAll never returned on this one (a stray ',' before the document).
  CHECK_THAT(read_a("stray_comma.yml", ",%YAMLmatri\n   rows: 1 0000\n   colc: 6\n   dt: d\nd t  aa: [ 2, 500, 500]\n"),
             Catch::Contains("starts a second document"));
  // Aliases: one aliased matrix in many poses would make a small file claim gigabytes.
  CHECK_THAT(read_a("alias.yml", "m: &m [1, 2]\na: 1\nposes:\n  - {mean: *m}\n  - {mean: *m}\n"),
             Catch::Contains(":4: holds an alias"));
  // A key twice in one map: yaml-cpp would take the first, PyYAML the last.
  CHECK_THAT(read_a("repeated.yml", "a: 1\nb: 2\na: 3\n"), Catch::Contains(":3: repeats the key 'a' in one map"));
  CHECK_THAT(read_a("repeated_inner.yml", "a: 1\nm: {x: 1, y: [{x: 2}], x: 3}\n"), Catch::Contains("repeats the key 'x'"));
  CHECK(read_a("same_key_elsewhere.yml", "a: 1\nm: {a: 2}\nn: [{a: 3}, {a: 4}]\n") == "1");
  // Deep nesting is bounded (YAML::DeepRecursion).
  CHECK_THAT(read_a("deep.yml", std::string(100000, '[')), Catch::Contains("malformed"));
}

TEST_CASE("YAML files as OpenCV and people write them are read", "[core][yaml_file]") {
  CHECK(read_a("plain.yml", "a: 3\nb:\n  - 1\n  - 2\n") == "3");
  CHECK(read_a("directive.yml", "%YAML:1.0\na: 3\n") == "3");  // OpenCV's first line
  CHECK(read_a("marker_comment.yml", "%YAML:1.0\n--- # the lens\na: 4\n") == "4");
  CHECK(read_a("document_end.yml", "%YAML:1.0\n---\na: 9\n...\n# the end\n") == "9");
  CHECK(read_a("comments.yml", "# a comment\n  # an indented comment\na: 5\n\n   \nc: [1,\n  2]\n") == "5");
  CHECK(read_a("indented_root.yml", "  a: 6\n  b: 7\n") == "6");
  CHECK(read_a("bom.yml", "\xEF\xBB\xBF" "a: 11\n") == "11");
  CHECK(read_a("signs.yml", "a: +12\n") == "12");
  CHECK(read_a("json.json", "{\n    \"b\": 1,\n  \"a\": 7\n}\n") == "7");
  CHECK_THAT(read_a("empty.yml", ""), Catch::Contains("'a' is missing"));
  // A file OpenCV writes: its matrix, with the !!opencv-matrix tag, reads as a matrix.
  const std::string file = written("opencv.yml", "");
  {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    fs << "a" << 8 << "m" << (cv::Mat_<double>(2, 2) << 1.5, -2, 1e-300, 0.1) << "s" << "[" << 1 << 2 << "]";
  }
  read_yaml_file(file, [&](const YAML::Node& root) {
    const FileKey key{file, ""};
    CHECK(key.integer(root, "a", 0, 10) == 8);
    const auto m = key.matrix(root, "m", FileMatrixElement::f64, 2);
    CHECK(m.rows == 2);
    CHECK(m.data == std::vector<double>{1.5, -2, 1e-300, 0.1});
    return 0;
  });
}

TEST_CASE("every exception of the parser or the reader becomes a ParseError naming the file",
          "[core][yaml_file]") {
  CHECK_THROWS_AS(read_yaml_file("/nonexistent/activesense.yml", [](const YAML::Node&) { return 0; }), ParseError);
  CHECK_THAT(read_a("unterminated.yml", "a: 1\nb: [1, 2\n"),
             Catch::Contains("activesense_yaml_unterminated.yml:") && Catch::Contains("malformed"));
  CHECK_THAT(read_a("tab.yml", "a:\n\t- 1\n"), Catch::Contains("malformed"));
  const std::string file = written("throws.yml", "a: 1\n");
  CHECK_THROWS_WITH(read_yaml_file(file, [](const YAML::Node&) -> int { throw std::runtime_error("boom"); }),
                    Catch::Contains("malformed: boom"));
  CHECK_THROWS_WITH(read_yaml_file(file, [&](const YAML::Node&) -> int { throw ParseError(file, 9, "mine"); }),
                    Catch::Contains(":9") && Catch::Contains("mine"));
  // yaml-cpp's own exceptions of a reader (a scalar subscripted, a bad conversion) too.
  CHECK_THROWS_WITH(read_yaml_file(file, [](const YAML::Node& root) { return root["a"].as<std::vector<int>>(); }),
                    Catch::Contains("malformed"));
}

TEST_CASE("file keys: numbers are plain scalars, finite and in range, and text is any scalar", "[core][yaml_file]") {
  const auto x = [](const std::string& text) {
    return with_key(text, [](const FileKey& key, const YAML::Node& root) {
      return std::to_string(key.number(root, "x", -10, 10));
    });
  };
  CHECK(x("x: 1.5") == std::to_string(1.5));
  CHECK(x("x: -.5") == std::to_string(-0.5));
  CHECK(x("x: 6.") == std::to_string(6.0));  // as OpenCV writes a round real
  CHECK(x("x: !!float 2") == std::to_string(2.0));
  CHECK_THAT(x("x: \"5\""), Catch::Contains("'x' must be a number"));  // a quoted string
  CHECK_THAT(x("x: 0x10"), Catch::Contains("must be a number, got '0x10'"));
  CHECK_THAT(x("x: 010"), Catch::Contains("must be a number, got '010'"));  // 10 or, in PyYAML, 8
  CHECK(x("x: 0.25") == std::to_string(0.25));
  CHECK(x("x: 1e-400") == std::to_string(0.0));  // below a double's range: 0, as strtod and PyYAML
  CHECK_THAT(x("x: nan"), Catch::Contains("must be a number, got 'nan'"));  // YAML's NaN is .nan
  CHECK_THAT(x("x: Infinity"), Catch::Contains("must be a number, got 'Infinity'"));
  CHECK_THAT(x("x: 1.5abc"), Catch::Contains("must be a number"));
  CHECK_THAT(x("x: --1"), Catch::Contains("must be a number"));
  CHECK_THAT(x("x: [1]"), Catch::Contains("must be a number"));
  CHECK_THAT(x("x: .inf"), Catch::Contains("in [-10, 10], got inf"));
  CHECK_THAT(x("x: -.Inf"), Catch::Contains("got -inf"));
  CHECK_THAT(x("x: .nan"), Catch::Contains("got nan"));
  CHECK_THAT(x("x: 1e400"), Catch::Contains("got inf"));
  CHECK_THAT(x("x: 11"), Catch::Contains("in [-10, 10], got 11"));
  CHECK_THAT(x("x: ~"), Catch::Contains("'x' is missing"));
  CHECK_THAT(x("x:"), Catch::Contains("'x' is missing"));
  CHECK_THAT(x("- 1"), Catch::Contains("'x' is missing"));  // the root is no map
  CHECK_THAT(with_key("x: 1.5", [](const FileKey& key, const YAML::Node& root) {
               return std::to_string(key.integer(root, "x", 0, 9));
             }),
             Catch::Contains("must be an integer, got 1.5"));
  const auto text = [](const std::string& yaml) {
    return with_key(yaml, [](const FileKey& key, const YAML::Node& root) { return key.text(root, "x", true); });
  };
  CHECK(text("x: /dev/ttyUSB0") == "/dev/ttyUSB0");
  CHECK(text("x: nan") == "nan");  // a word, not a number
  CHECK(text("x: \"a: b\"") == "a: b");
  CHECK(text("x: \"12\"") == "12");
  CHECK_THAT(text("x: 12"), Catch::Contains("'x' must be a string"));  // a number
  CHECK_THAT(text("x: \"\""), Catch::Contains("must not be empty"));
  CHECK_THAT(text("x: {a: 1}"), Catch::Contains("must be a string"));
}

TEST_CASE("file keys: a map of strings reads every scalar as written and emit_string_map writes it back",
          "[core][yaml_file]") {
  const auto strings = [](const std::string& yaml) {
    return with_key(yaml, [](const FileKey& key, const YAML::Node& root) {
      std::string out;
      for (const auto& [k, v] : key.string_map(root["m"], "m")) out += k + "=" + v + ";";
      return out;
    });
  };
  CHECK(strings("m: {b: 0.10, a: text, c: \"7\"}") == "a=text;b=0.10;c=7;");
  CHECK(strings("m: {}") == "");
  CHECK_THAT(strings("m: [1, 2]"), Catch::Contains("'m' must be a map"));
  CHECK_THAT(strings("m: {[1]: x}"), Catch::Contains("'m' must have strings as keys"));
  CHECK_THAT(strings("m: {a: [1]}"), Catch::Contains("'m.a' must be a string"));
  YAML::Emitter out;
  activesense::core::emit_string_map(out, {{"seed", "3"}, {"name", "a: b"}});
  const YAML::Node back = YAML::Load(out.c_str());
  CHECK(back["seed"].Scalar() == "3");
  CHECK(back["seed"].Tag() == "!");  // quoted: a string, not a number, for PyYAML too
  CHECK(back["name"].Scalar() == "a: b");
}

TEST_CASE("file keys: a matrix's header is checked against its data and its elements against their type",
          "[core][yaml_file]") {
  const auto matrix = [](const std::string& text, FileMatrixElement element, int cols = -1) {
    return with_key(text, [&](const FileKey& key, const YAML::Node& root) {
      const auto m = key.matrix(root, "m", element, cols);
      std::string result = std::to_string(m.rows) + "x" + std::to_string(m.cols) + ":";
      for (const double v : m.data) result += " " + yaml_number(v);
      return result;
    });
  };
  CHECK(matrix("m: {rows: 1, cols: 3, dt: u, data: [0, 1, 255]}", FileMatrixElement::u8) == "1x3: 0 1 255");
  CHECK(matrix("m: !!opencv-matrix {rows: 2, cols: 1, dt: f, data: [1.5, -3]}", FileMatrixElement::f32) ==
        "2x1: 1.5 -3");
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: u, data: [256]}", FileMatrixElement::u8),
             Catch::Contains("'m' must hold finite numbers in [0, 255], holds 256"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: u, data: [\"1\"]}", FileMatrixElement::u8),
             Catch::Contains("'m' must be a number"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: u, data: [0.5]}", FileMatrixElement::u8),
             Catch::Contains("must hold integers"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: f, data: [1e39]}", FileMatrixElement::f32),
             Catch::Contains("holds 9.99"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: d, data: [1]}", FileMatrixElement::f32),
             Catch::Contains("must hold elements of type 'f'"));
  CHECK_THAT(matrix("m: {rows: 2, cols: 2, dt: d, data: [1, 2, 3]}", FileMatrixElement::f64),
             Catch::Contains("declares 4 elements, its data holds 3"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 2, dt: d, data: [1, 2]}", FileMatrixElement::f64, 3),
             Catch::Contains("must have 3 columns, has 2"));
  CHECK_THAT(matrix("m: {rows: 100000, cols: 100000, dt: d, data: [1]}", FileMatrixElement::f64),
             Catch::Contains("declares 10000000000 elements, more than 16777216"));
  CHECK_THAT(matrix("m: {rows: 1, cols: 1, dt: d}", FileMatrixElement::f64), Catch::Contains("'m.data' is missing"));
  CHECK_THAT(matrix("m: [1, 2]", FileMatrixElement::f64), Catch::Contains("must be a matrix"));
}

TEST_CASE("yaml_number writes numbers that yaml-cpp reads back exactly, with a '.' in every real",
          "[core][yaml_file]") {
  CHECK(yaml_number(1e-8) == "1.0e-08");  // YAML 1.1 (PyYAML) reads 1e-08 as a string
  CHECK(yaml_number(1e20) == "1.0e+20");
  CHECK(yaml_number(128) == "128");
  CHECK(yaml_number(0.1) == "0.10000000000000001");
  CHECK(yaml_number(double(0.03f), 9) == "0.0299999993");
  CHECK_THROWS_AS(yaml_number(std::numeric_limits<double>::quiet_NaN()), activesense::core::InvalidArgument);
  for (const double v : {0.1, -1.0 / 3.0, 6.02214076e23, 5e-324, std::numeric_limits<double>::max(), -0.0}) {
    const std::string file = "f";
    CHECK(FileKey{file, ""}.finite(YAML::Load("x: " + yaml_number(v)), "x") == v);
  }
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "m" << YAML::Value;
  activesense::core::emit_matrix(out, 1, 2, FileMatrixElement::f32, {double(0.1f), 2.0});
  out << YAML::EndMap;
  CHECK(std::string(out.c_str()) == "m:\n  rows: 1\n  cols: 2\n  dt: f\n  data: [0.100000001, 2]");
  const std::string file = written("emitted.yml", "");
  activesense::core::write_yaml_file(file, out);
  CHECK(with_key(std::string(out.c_str()), [](const FileKey& key, const YAML::Node& root) {
          return std::to_string(float(key.matrix(root, "m", FileMatrixElement::f32).data[0]) == 0.1f);
        }) == "1");
  CHECK_THROWS_AS(activesense::core::write_yaml_file("/nonexistent/dir/x.yml", out), ParseError);
}

TEST_CASE("write_yaml_file replaces a file whole, and leaves nothing behind when it cannot", "[core][yaml_file]") {
  const std::string file = written("replaced.yml", "old: 1\n");
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "new" << YAML::Value << 2 << YAML::EndMap;
  activesense::core::write_yaml_file(file, out);
  std::string text(std::size_t(std::filesystem::file_size(file)), '\0');
  std::ifstream(file, std::ios::binary).read(text.data(), std::streamsize(text.size()));
  CHECK(text == "new: 2\n");
  CHECK_FALSE(std::filesystem::exists(file + ".part"));
  // A folder in the file's place: the rename fails, the folder stays, the part file is removed.
  const std::filesystem::path folder = std::filesystem::path(file).parent_path() / "folder_in_the_way.yml";
  std::filesystem::create_directories(folder / "inside");
  CHECK_THROWS_WITH(activesense::core::write_yaml_file(folder.string(), out), Catch::Contains("renaming"));
  CHECK(std::filesystem::is_directory(folder / "inside"));
  CHECK_FALSE(std::filesystem::exists(folder.string() + ".part"));
  std::filesystem::remove_all(folder);
}
