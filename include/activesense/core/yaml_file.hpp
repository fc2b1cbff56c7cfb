#pragma once
/// \file
/// The project's YAML files at the library's boundary (classifier models, zoom lens tables, run
/// metadata, head configurations, camera_info), read and written with yaml-cpp. The files are
/// plain YAML that PyYAML and yaml-cpp read; files written by OpenCV's FileStorage (a
/// `%YAML:1.0` first line, `!!opencv-matrix` tags) and JSON files read alike.
///
/// Not OpenCV's FileStorage parser: fuzzing found one input shape after another on which OpenCV
/// 4.6's YAML parser never returns (a document marker with a directive on its line, a NUL byte in
/// a key, a sequence after a document's end, ...: docs/reliability.md), and it lets
/// std::length_error escape and allocates a matrix as large as its header declares. yaml-cpp
/// bounds its nesting (YAML::DeepRecursion) and is fuzzed by OSS-Fuzz.
///
/// read_yaml_file() turns every exception of the parser or the reader into one core::ParseError
/// naming the file (and the line, where the parser knows it); FileKey checks a key's value (type,
/// finite, range; a matrix's declared size against its data) before any conversion.

#include <cfloat>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"

namespace activesense::core {

/// The most elements FileKey::matrix() reads into one matrix: 2^24.
inline constexpr std::size_t max_file_matrix_elements = std::size_t(1) << 24;

namespace detail {

/// The 1-based line of a parser's mark, 0 when it has none.
inline std::size_t line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : std::size_t(mark.line) + 1; }

/// What the parser reports of a document that the readers must not see: where the last
/// document started, the first alias (`*name`: the project's files hold none, and an aliased
/// matrix repeated in a thousand poses makes a small file claim gigabytes), and the first key
/// repeated within a map (yaml-cpp's lookup takes the first, PyYAML the last).
class DocumentCheck : public YAML::EventHandler {
 public:
  YAML::Mark last_document = YAML::Mark::null_mark(), first_alias = YAML::Mark::null_mark(),
             first_repeated_key = YAML::Mark::null_mark();
  std::string repeated_key;

  void OnDocumentStart(const YAML::Mark& mark) override {
    last_document = mark;
    nodes_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { node(); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    if (first_alias.is_null()) first_alias = mark;
    node();
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    if (node() && !nodes_.back().keys.insert(value).second && first_repeated_key.is_null()) {
      first_repeated_key = mark;
      repeated_key = value;
    }
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node();
    nodes_.push_back({false, true, {}});
  }
  void OnSequenceEnd() override { nodes_.pop_back(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node();
    nodes_.push_back({true, true, {}});
  }
  void OnMapEnd() override { nodes_.pop_back(); }

 private:
  struct Collection {
    bool map;
    bool at_key;  // a map's next node is a key
    std::set<std::string> keys;
  };
  // A node in the innermost collection; whether it is a map's key.
  bool node() {
    if (nodes_.empty() || !nodes_.back().map) return false;
    const bool key = nodes_.back().at_key;
    nodes_.back().at_key = !key;
    return key;
  }
  std::vector<Collection> nodes_;
};

/// The checks of DocumentCheck on the first document of `text`, and where a second one starts
/// (its line, 0 when there is none). The parser is asked for two documents and no more:
/// yaml-cpp 0.7's YAML::LoadAll never returns on some malformed input (a stray ',' before a
/// document makes every further call report one more, without reading on:
/// tests/fuzz/corpus/lens_file/hang_load_all_stray_comma.yml).
struct DocumentFindings {
  std::size_t second_document_line = 0;
  DocumentCheck first;
};
inline DocumentFindings check_document(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentFindings findings;
  if (!parser.HandleNextDocument(findings.first)) return findings;
  DocumentCheck second;
  if (parser.HandleNextDocument(second)) {
    findings.second_document_line = std::max<std::size_t>(line_of(second.last_document), 1);
  }
  return findings;
}

}  // namespace detail

/// Parses the YAML (or JSON) file `file` and returns read(root), root a const YAML::Node (null
/// for an empty file). A core::ParseError from `read` passes unchanged; a file that cannot be
/// opened, that does not parse (with the parser's line), that holds more than one document (a
/// file OpenCV's FileStorage::APPEND wrote to), an alias or a key twice in one map, and any other
/// exception of `read` become a ParseError(file, line, reason).
template <typename Read>
auto read_yaml_file(const std::string& file, Read&& read) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file, 0, "cannot be opened");
  std::ostringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  try {
    const detail::DocumentFindings findings = detail::check_document(text);
    if (!findings.first.first_alias.is_null()) {
      throw ParseError(file, detail::line_of(findings.first.first_alias), "holds an alias (*name): not supported");
    }
    if (!findings.first.first_repeated_key.is_null()) {
      throw ParseError(file, detail::line_of(findings.first.first_repeated_key),
                       "repeats the key '" + findings.first.repeated_key + "' in one map");
    }
    if (findings.second_document_line != 0) {
      throw ParseError(file, findings.second_document_line, "starts a second document: a file holds one");
    }
    const YAML::Node root = YAML::Load(text);
    return std::forward<Read>(read)(root);
  } catch (const ParseError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ParseError(file, detail::line_of(e.mark), "malformed: " + e.msg);
  } catch (const std::exception& e) {
    throw ParseError(file, 0, std::string("malformed: ") + e.what());
  }
}

/// A number as YAML text that yaml-cpp and PyYAML read back as the same value: the shortest of
/// `digits` significant digits (17 give a double back, 9 a float), and a real written with a '.'
/// before its exponent ("1.0e-08": YAML 1.1, PyYAML's, reads "1e-08" as a string). Non-finite
/// values are refused (core::InvalidArgument): the project's files hold none.
inline std::string yaml_number(double value, int digits = 17) {
  require_finite("a number written to a YAML file", value);
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  std::string result(text);
  const auto exponent = result.find('e');
  if (exponent != std::string::npos && result.find('.') == std::string::npos) result.insert(exponent, ".0");
  return result;
}

/// The element types of a matrix in a file, by OpenCV's names for them (`dt`).
enum class FileMatrixElement : char { u8 = 'u', f32 = 'f', f64 = 'd' };

/// A matrix read from a file: rows x cols numbers, row-major.
struct FileMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;
};

/// Emits the matrix map {rows, cols, dt, data} (OpenCV's layout of a matrix, without its
/// `!!opencv-matrix` tag, which PyYAML does not read) of the row-major `data` at the current
/// value of `out`; f32 elements are written with 9 significant digits, f64 with 17.
inline void emit_matrix(YAML::Emitter& out, int rows, int cols, FileMatrixElement element,
                        const std::vector<double>& data) {
  require(data.size() == std::size_t(rows) * std::size_t(cols), "matrix data", data.size(),
          "must hold rows x cols numbers");
  out << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << rows << YAML::Key << "cols" << YAML::Value << cols
      << YAML::Key << "dt" << YAML::Value << std::string(1, char(element)) << YAML::Key << "data" << YAML::Value
      << YAML::Flow << YAML::BeginSeq;
  for (const double v : data) out << yaml_number(v, element == FileMatrixElement::f64 ? 17 : 9);
  out << YAML::EndSeq << YAML::EndMap;
}

/// Emits `strings` as a map of double-quoted strings (values that look like numbers stay strings
/// for PyYAML too) at the current value of `out`.
inline void emit_string_map(YAML::Emitter& out, const std::map<std::string, std::string>& strings) {
  out << YAML::BeginMap;
  for (const auto& [key, value] : strings) out << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value;
  out << YAML::EndMap;
}

/// Writes the document of `out` to `file`, whole or not at all: into `file`.part, then renamed
/// over `file`, so that a program killed while writing (a recorder rewriting a run's
/// metadata.yml, a training saving its models) leaves the old file or the new one, never half
/// of one. Throws core::ParseError when the file cannot be written or the emitter is in error (a
/// map left open, ...).
inline void write_yaml_file(const std::string& file, const YAML::Emitter& out) {
  if (!out.good()) throw ParseError(file, 0, "cannot be written: " + out.GetLastError());
  const std::string part = file + ".part";
  std::ofstream stream(part, std::ios::binary);
  stream << out.c_str() << '\n';
  stream.close();  // the last bytes reach the disk here: a full disk fails here
  if (!stream) {
    std::remove(part.c_str());
    throw ParseError(file, 0, "cannot be written");
  }
  if (std::rename(part.c_str(), file.c_str()) != 0) {
    std::remove(part.c_str());
    throw ParseError(file, 0, "cannot be written (renaming " + part + " over it failed)");
  }
}

/// Where a key is read: the file, and the path of the enclosing map ("ptu." or "") that the
/// messages name with the key.
struct FileKey {
  const std::string& file;
  std::string where;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ParseError(file, 0, "'" + where + key + "' " + reason);
  }
  /// Whether `node` is a map that has `key` with a value (not null).
  static bool has(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) return false;
    const YAML::Node value = node[key];
    return value.IsDefined() && !value.IsNull();
  }
  /// The value at `key`; a ParseError if it is missing or null.
  YAML::Node child(const YAML::Node& node, const std::string& key) const {
    if (!has(node, key)) fail(key, "is missing");
    return node[key];
  }
  /// The number at `key` (an integer or a real), finite and in [lo, hi].
  double number(const YAML::Node& node, const std::string& key, double lo, double hi) const {
    const double result = to_number(child(node, key), key);
    if (!(result >= lo && result <= hi)) {
      fail(key, "must be a finite number in [" + detail::describe(lo) + ", " + detail::describe(hi) + "], got " +
                    detail::describe(result));
    }
    return result;
  }
  /// The number at `key`, any finite value.
  double finite(const YAML::Node& node, const std::string& key) const {
    return number(node, key, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  }
  /// The number at `key` when present, else `fallback`.
  double number_or(const YAML::Node& node, const std::string& key, double fallback, double lo, double hi) const {
    return has(node, key) ? number(node, key, lo, hi) : fallback;
  }
  /// The map `node`, named `name` in messages, as strings: every key and value a scalar (a number
  /// kept as it is written).
  std::map<std::string, std::string> string_map(const YAML::Node& node, const std::string& name) const {
    if (!node.IsMap()) fail(name, "must be a map");
    std::map<std::string, std::string> result;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) fail(name, "must have strings as keys");
      const std::string& entry_key = entry.first.Scalar();
      if (!entry.second.IsScalar()) fail(name + "." + entry_key, "must be a string");
      result[entry_key] = entry.second.Scalar();
    }
    return result;
  }
  /// The integer at `key` (an integral number), in [lo, hi].
  int integer(const YAML::Node& node, const std::string& key, int lo, int hi) const {
    const double value = number(node, key, lo, hi);
    if (value != std::floor(value)) fail(key, "must be an integer, got " + detail::describe(value));
    return int(value);
  }
  /// The string at `key`: a scalar, not a plain number (`7`; `"7"` is a string); `non_empty`
  /// refuses "".
  std::string text(const YAML::Node& node, const std::string& key, bool non_empty = false) const {
    const YAML::Node value = child(node, key);
    if (!value.IsScalar() || (value.Tag() == "?" && plain_number(value.Scalar()))) fail(key, "must be a string");
    std::string result = value.Scalar();
    if (non_empty && result.empty()) fail(key, "must not be empty");
    return result;
  }
  /// The sequence at `key`, or an empty node when the key is absent; a ParseError if it is
  /// something else.
  YAML::Node sequence_or_none(const YAML::Node& node, const std::string& key) const {
    if (!has(node, key)) return YAML::Node(YAML::NodeType::Sequence);
    const YAML::Node value = node[key];
    if (!value.IsSequence()) fail(key, "must be a sequence");
    return value;
  }
  /// The `rows` x `cols` numbers, row-major, of the plain matrix map at `key` ({rows, cols,
  /// data}, as ROS's camera_info files hold K, D, R and P), each finite; `cols` < 0: any count of
  /// columns (at most 64) in one row.
  std::vector<double> numbers(const YAML::Node& node, const std::string& key, int rows, int cols) const {
    const YAML::Node value = child(node, key);
    if (!value.IsMap()) fail(key, "must be a map of rows, cols and data");
    const FileKey inner{file, where + key + "."};
    const int r = inner.integer(value, "rows", rows, rows);
    const int c = cols >= 0 ? inner.integer(value, "cols", cols, cols) : inner.integer(value, "cols", 0, 64);
    return elements(value, std::size_t(r) * std::size_t(c), key, std::to_string(r) + " x " + std::to_string(c) + " numbers",
                    -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  }
  /// The matrix at `key` ({rows, cols, dt, data}, as OpenCV writes a matrix, its tag optional) of
  /// elements `element` (integers in [0, 255] for u8, within float's range for f32), with `cols`
  /// columns (any when negative), at most max_file_matrix_elements elements.
  FileMatrix matrix(const YAML::Node& node, const std::string& key, FileMatrixElement element, int cols = -1) const {
    const YAML::Node value = child(node, key);
    if (!value.IsMap()) fail(key, "must be a matrix (rows, cols, dt, data)");
    const FileKey inner{file, where + key + "."};
    FileMatrix result;
    result.rows = inner.integer(value, "rows", 0, 1 << 30);
    result.cols = inner.integer(value, "cols", 0, 1 << 30);
    if (inner.text(value, "dt") != std::string(1, char(element))) {
      fail(key, std::string("must hold elements of type '") + char(element) + "'");
    }
    if (cols >= 0 && result.cols != cols) {
      fail(key, "must have " + std::to_string(cols) + " columns, has " + std::to_string(result.cols));
    }
    const std::size_t count = std::size_t(result.rows) * std::size_t(result.cols);
    if (count > max_file_matrix_elements) {
      fail(key, "declares " + std::to_string(count) + " elements, more than " +
                    std::to_string(max_file_matrix_elements));
    }
    const double bound = element == FileMatrixElement::u8    ? 255.0
                         : element == FileMatrixElement::f32 ? double(FLT_MAX)
                                                             : std::numeric_limits<double>::max();
    result.data = elements(value, count, key, std::to_string(count) + " elements", element == FileMatrixElement::u8 ? 0.0 : -bound, bound);
    if (element == FileMatrixElement::u8) {
      for (const double v : result.data) {
        if (v != std::floor(v)) fail(key, "must hold integers in [0, 255]");
      }
    }
    return result;
  }

 private:
  /// The number a scalar's text writes (decimal, an optional sign, YAML's .inf and .nan; beyond
  /// a double's range an infinity, which the range checks refuse), or false.
  static bool parse_number(std::string text, double& result) {
    const bool negative = !text.empty() && text[0] == '-';
    if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
    const double infinity = std::numeric_limits<double>::infinity();
    if (text == ".inf" || text == ".Inf" || text == ".INF") {
      result = negative ? -infinity : infinity;
      return true;
    }
    if (text == ".nan" || text == ".NaN" || text == ".NAN") {
      result = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    // Decimal only: a digit or '.' first (from_chars would take "nan", "inf", "Infinity"), and
    // no leading zero before a digit ("010": 10 in YAML 1.2, 8 in PyYAML's YAML 1.1).
    if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.')) return false;
    if (text.size() > 1 && text[0] == '0' && std::isdigit(static_cast<unsigned char>(text[1]))) return false;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, result);
    if (stop != end || error == std::errc::invalid_argument) return false;
    if (error == std::errc::result_out_of_range) result = std::strtod(text.c_str(), nullptr);  // 0 or inf
    if (negative) result = -result;
    return true;
  }
  static bool plain_number(const std::string& text) {
    double ignored = 0.0;
    return parse_number(text, ignored);
  }
  /// A scalar's number: plain (a quoted "5" is a string) or tagged !!int / !!float.
  double to_number(const YAML::Node& value, const std::string& key) const {
    const std::string& tag = value.Tag();
    if (!value.IsScalar() ||
        (tag != "?" && tag != "tag:yaml.org,2002:int" && tag != "tag:yaml.org,2002:float")) {
      fail(key, "must be a number");
    }
    double result = 0.0;
    if (!parse_number(value.Scalar(), result)) fail(key, "must be a number, got '" + value.Scalar() + "'");
    return result;
  }
  /// The `count` numbers (`declared` in messages) of the sequence `data` of the matrix map
  /// `matrix` at `key`, each in [lo, hi].
  std::vector<double> elements(const YAML::Node& matrix, std::size_t count, const std::string& key,
                               const std::string& declared, double lo, double hi) const {
    const YAML::Node data = FileKey{file, where + key + "."}.child(matrix, "data");
    if (!data.IsSequence() || data.size() != count) {
      fail(key, "declares " + declared + ", its data holds " +
                    std::to_string(data.IsSequence() ? data.size() : 0));
    }
    std::vector<double> result;
    result.reserve(count);
    for (const YAML::Node& element : data) {
      const double v = to_number(element, key);
      if (!(v >= lo && v <= hi)) fail(key, "must hold finite numbers in [" + detail::describe(lo) + ", " +
                                               detail::describe(hi) + "], holds " + detail::describe(v));
      result.push_back(v);
    }
    return result;
  }
};

}  // namespace activesense::core
