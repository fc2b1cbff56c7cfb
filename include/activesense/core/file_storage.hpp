#pragma once
/// \file
/// Reading OpenCV FileStorage files (YAML, JSON) at the library's boundary. OpenCV 4.6's parser
/// lets more than cv::Exception escape from malformed input (an 18-byte YAML file makes it throw
/// std::length_error) and allocates a matrix as large as its header declares before it checks
/// the data: read_file_storage() turns every exception of the parser into one core::ParseError
/// naming the file, and the read_* functions check a key's value (type, finite, range; a
/// matrix's declared size against its data) before any conversion or allocation.

#include <cmath>
#include <cstddef>
#include <exception>
#include <fstream>
#include <istream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"

namespace activesense::core {

/// The most elements read_matrix() reads into one matrix: 2^24 (a 128 MB matrix of doubles);
/// a header that declares more is refused before OpenCV allocates it.
inline constexpr std::size_t max_file_matrix_elements = std::size_t(1) << 24;

namespace detail {

/// A line that OpenCV 4.6's YAML parser never returns from, found by fuzzing; a file that has
/// one is refused before it parses.
struct UnparsableLine {
  std::size_t number = 0;  ///< 1-based; 0 when there is none
  std::string reason;
};

/// Finds the first line of `file` that
/// - holds a NUL byte (no YAML, JSON or XML text does): the parser never returns on one inside a
///   key (tests/fuzz/corpus/wavelet_model/hang_nul_bytes.yml);
/// and, in a YAML file (JSON and XML files have no such rules), that
/// - begins with a document marker, `---` or `...`, and has more than a comment after it: the
///   parser never returns when such a line carries a directive (`---%YAML:1.0`, then a plain
///   scalar on a later line: 37 bytes, tests/fuzz/corpus/lens_file/hang_directive_after_marker.yml)
///   or more markers (`...--...`, tests/fuzz/corpus/lens_file/hang_document_end_with_content.yml);
/// - follows the document end marker `...` with content, or starts a second document (a second
///   `---`): the files hold one document, and the parser never returns when a sequence follows
///   a document's end (`a: 1`, `...`, `-`:
///   tests/fuzz/corpus/head_config/hang_sequence_after_document_end.yml) or begins an indented
///   second document (`---`, ` -L:1.0`, `---`, ` -`:
///   tests/fuzz/corpus/head_config/hang_second_document.yml);
/// - is indented less than the document's first content line: in YAML that line can belong to
///   no node (the root's keys share one indentation), and the parser never returns when a
///   sequence follows it (`  b: 6`, ` c:`, ` - 1`: tests/fuzz/corpus/run_metadata/
///   hang_root_dedent.yml).
/// A marker stands alone on its line and the root's keys begin in column 0 in the files OpenCV
/// writes, and in YAML as people write it. All found by fuzzing OpenCV 4.6. Not accepted either:
/// a file OpenCV appended to (FileStorage::APPEND writes a second document after `...`). A UTF-8
/// byte order mark is skipped here (OpenCV 4.6 then refuses it; read_yaml_file strips it).
inline UnparsableLine unparsable_line(std::istream& in) {
  std::string line;
  std::size_t root_indent = std::string::npos;  // of the document's first content line
  std::size_t document_start = 0;                 // the line of the '---'
  std::size_t document_end = 0;                   // the line of the '...'
  bool first = true;
  bool yaml = true;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // a UTF-8 BOM
    if (line.find('\0') != std::string::npos) return {number, "holds a NUL byte: not a text file"};
    if (!yaml || line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
    const std::size_t indent = line.find_first_not_of(' ');
    if (first) {
      first = false;
      yaml = line[indent] != '{' && line[indent] != '[' && line[indent] != '<';  // JSON, XML
      if (!yaml) continue;
    }
    if (line.compare(0, 3, "---") == 0 || line.compare(0, 3, "...") == 0) {
      const std::size_t rest = line.find_first_not_of(" \t\r", 3);
      if (rest != std::string::npos && line[rest] != '#') {
        return {number, "the document marker '" + line.substr(0, 3) + "' must stand alone on its line"};
      }
      if (line[0] == '.') {
        document_end = number;
        continue;
      }
      if (document_start != 0 || document_end != 0 || root_indent != std::string::npos) {
        return {number, "starts a second document: a file holds one"};
      }
      document_start = number;
      continue;
    }
    if (line[line.find_first_not_of(" \t")] == '#' || line[indent] == '%') continue;  // a comment, a directive
    if (document_end != 0) {
      return {number, "follows the document end marker '...' of line " + std::to_string(document_end) +
                          ": a file holds one document"};
    }
    if (root_indent == std::string::npos) {
      root_indent = indent;
    } else if (indent < root_indent) {
      return {number, "is indented less than the document's first line (" + std::to_string(root_indent) +
                          " spaces): it belongs to no node"};
    }
  }
  return {};
}

/// The checks of a file; none for a gzip-compressed one (`.gz`, which OpenCV decompresses).
inline UnparsableLine unparsable_line(const std::string& file) {
  if (file.size() >= 3 && file.compare(file.size() - 3, 3, ".gz") == 0) return {};
  std::ifstream in(file, std::ios::binary);
  return unparsable_line(in);
}

/// read(open()), every exception but a ParseError turned into ParseError(name, 0, "malformed").
template <typename Open, typename Read>
auto parse_storage(const std::string& name, Open&& open, Read&& read) {
  try {
    cv::FileStorage fs = std::forward<Open>(open)();
    if (!fs.isOpened()) throw ParseError(name, 0, "cannot be opened");
    return std::forward<Read>(read)(fs);
  } catch (const ParseError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw ParseError(name, 0, "malformed: " + e.msg);
  } catch (const std::exception& e) {
    throw ParseError(name, 0, std::string("malformed: ") + e.what());
  }
}

}  // namespace detail

/// Opens `file` for reading and returns read(fs). A core::ParseError from `read` passes
/// unchanged; any other exception (cv::Exception, std::length_error, std::bad_alloc, ...)
/// becomes ParseError(file, 0, "malformed: <what>"). A line that OpenCV's parser would not
/// return from (detail::unparsable_line) is refused before it parses.
template <typename Read>
auto read_file_storage(const std::string& file, Read&& read) {
  if (const detail::UnparsableLine bad = detail::unparsable_line(file); bad.number != 0) {
    throw ParseError(file, bad.number, bad.reason);
  }
  return detail::parse_storage(
      file, [&] { return cv::FileStorage(file, cv::FileStorage::READ); }, std::forward<Read>(read));
}

/// Reads the YAML file `file` as read_file_storage() does, also when it lacks OpenCV's
/// `%YAML:1.0` directive (which OpenCV's parser requires and YAML as other tools write it, ROS's
/// camera_info files for one, does not have): the directive is added in memory.
template <typename Read>
auto read_yaml_file(const std::string& file, Read&& read) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file, 0, "cannot be opened");
  std::ostringstream content;
  content << in.rdbuf();
  std::string text = content.str();
  std::istringstream lines(text);
  if (const detail::UnparsableLine bad = detail::unparsable_line(lines); bad.number != 0) {
    throw ParseError(file, bad.number, bad.reason);
  }
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 BOM
  if (text.compare(0, 5, "%YAML") != 0) text = "%YAML:1.0\n" + text;
  return detail::parse_storage(
      file,
      [&] { return cv::FileStorage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML); },
      std::forward<Read>(read));
}

/// Where a key is read: the file, and the path of the enclosing map ("ptu." or "") that the
/// messages name with the key.
struct FileKey {
  const std::string& file;
  std::string where;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ParseError(file, 0, "'" + where + key + "' " + reason);
  }
  /// The value at `key`; a ParseError if it is missing.
  cv::FileNode child(const cv::FileNode& node, const std::string& key) const {
    const cv::FileNode value = node.isMap() ? node[key] : cv::FileNode();
    if (value.empty() || value.isNone()) fail(key, "is missing");
    return value;
  }
  /// The number at `key` (an integer or a real), finite and in [lo, hi].
  double number(const cv::FileNode& node, const std::string& key, double lo, double hi) const {
    const cv::FileNode value = child(node, key);
    if (!value.isReal() && !value.isInt()) fail(key, "must be a number");
    const double result = double(value);
    if (!(result >= lo && result <= hi)) {
      fail(key, "must be a finite number in [" + detail::describe(lo) + ", " + detail::describe(hi) + "], got " +
                    detail::describe(result));
    }
    return result;
  }
  /// The number at `key`, any finite value.
  double finite(const cv::FileNode& node, const std::string& key) const {
    return number(node, key, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  }
  /// The number at `key` when present, else `fallback`.
  double number_or(const cv::FileNode& node, const std::string& key, double fallback, double lo, double hi) const {
    return node.isMap() && !node[key].empty() ? number(node, key, lo, hi) : fallback;
  }
  /// The integer at `key` (an integral number), in [lo, hi].
  int integer(const cv::FileNode& node, const std::string& key, int lo, int hi) const {
    const double value = number(node, key, lo, hi);
    if (value != std::floor(value)) fail(key, "must be an integer, got " + detail::describe(value));
    return int(value);
  }
  /// The string at `key`; `non_empty` refuses "".
  std::string text(const cv::FileNode& node, const std::string& key, bool non_empty = false) const {
    const cv::FileNode value = child(node, key);
    if (!value.isString()) fail(key, "must be a string");
    std::string result(value);
    if (non_empty && result.empty()) fail(key, "must not be empty");
    return result;
  }
  /// The `rows` x `cols` numbers, row-major, of the plain matrix map at `key` ({rows, cols,
  /// data}, as ROS's camera_info files hold K, D, R and P), each finite; `cols` < 0: any count of
  /// columns (at most 64) in one row.
  std::vector<double> numbers(const cv::FileNode& node, const std::string& key, int rows, int cols) const {
    const cv::FileNode value = child(node, key);
    if (!value.isMap()) fail(key, "must be a map of rows, cols and data");
    const FileKey inner{file, where + key + "."};
    const int r = inner.integer(value, "rows", rows, rows);
    const int c = cols >= 0 ? inner.integer(value, "cols", cols, cols) : inner.integer(value, "cols", 0, 64);
    const cv::FileNode data = inner.child(value, "data");
    if (!data.isSeq() || data.size() != std::size_t(r) * std::size_t(c)) {
      fail(key, "declares " + std::to_string(r) + " x " + std::to_string(c) + " numbers, its data holds " +
                    std::to_string(data.isSeq() ? data.size() : 0));
    }
    std::vector<double> result;
    for (const cv::FileNode& element : data) {
      if (!element.isReal() && !element.isInt()) fail(key, "must hold numbers");
      result.push_back(double(element));
      if (!std::isfinite(result.back())) fail(key, "must hold finite numbers");
    }
    return result;
  }
  /// The matrix at `key` (an !!opencv-matrix of element type `type`: CV_8U, CV_32F or CV_64F,
  /// one channel) with `cols` columns (any when negative) and at most max_file_matrix_elements
  /// elements; its header is checked against its data before anything is allocated.
  cv::Mat matrix(const cv::FileNode& node, const std::string& key, int type, int cols = -1) const {
    const cv::FileNode value = child(node, key);
    if (!value.isMap()) fail(key, "must be a matrix (rows, cols, dt, data)");
    const FileKey inner{file, where + key + "."};
    const int r = inner.integer(value, "rows", 0, 1 << 30);
    const int c = inner.integer(value, "cols", 0, 1 << 30);
    const char* dt = type == CV_8U ? "u" : type == CV_32F ? "f" : type == CV_64F ? "d" : nullptr;
    if (dt == nullptr) fail(key, "is read as an unsupported element type");
    if (inner.text(value, "dt") != dt) fail(key, std::string("must hold elements of type '") + dt + "'");
    if (cols >= 0 && c != cols) fail(key, "must have " + std::to_string(cols) + " columns, has " + std::to_string(c));
    const std::size_t elements = std::size_t(r) * std::size_t(c);
    if (elements > max_file_matrix_elements) {
      fail(key, "declares " + std::to_string(elements) + " elements, more than " +
                    std::to_string(max_file_matrix_elements));
    }
    const cv::FileNode data = value["data"];
    if (!data.isSeq() || data.size() != elements) {
      fail(key, "declares " + std::to_string(elements) + " elements, its data holds " + std::to_string(data.size()));
    }
    cv::Mat result;
    value >> result;
    if (result.type() != type || std::size_t(result.total()) != elements) fail(key, "could not be read");
    return result;
  }
};

}  // namespace activesense::core
