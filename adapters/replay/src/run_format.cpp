#include "activesense/replay/run_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <opencv2/core.hpp>

#include "activesense/core/error.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
#include "activesense/version.hpp"

namespace activesense::replay {

using hw::DeviceStatus;

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string format_record(const Record& record) {
  std::string line = std::to_string(record.stamp_ns) + ' ' + record.device + ' ' + record.kind + ' ' +
                     hw::to_string(record.status);
  for (const auto& field : record.fields) line += ' ' + field;
  return line;
}

std::optional<DeviceStatus> parse_status(const std::string& text) {
  for (const DeviceStatus s : {DeviceStatus::ok, DeviceStatus::timeout, DeviceStatus::fault, DeviceStatus::not_active,
                               DeviceStatus::invalid_argument, DeviceStatus::invalid_reading,
                               DeviceStatus::end_of_stream, DeviceStatus::unsupported, DeviceStatus::too_old,
                               DeviceStatus::not_yet}) {
    if (text == hw::to_string(s)) return s;
  }
  return std::nullopt;
}

Record parse_record(const std::string& text, const std::string& file, std::size_t line) {
  std::istringstream in(text);
  std::string stamp, status;
  Record record;
  record.line = line;
  if (!(in >> stamp >> record.device >> record.kind >> status)) {
    throw core::ParseError(file, line, "a record needs <stamp_ns> <device> <kind> <status>, got '" + text + "'");
  }
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(stamp.c_str(), &end, 10);
  if (errno != 0 || end != stamp.c_str() + stamp.size()) {
    throw core::ParseError(file, line, "stamp '" + stamp + "' is not an integer of nanoseconds");
  }
  record.stamp_ns = value;
  const auto parsed = parse_status(status);
  if (!parsed) throw core::ParseError(file, line, "unknown status '" + status + "'");
  record.status = *parsed;
  for (std::string field; in >> field;) record.fields.push_back(field);
  return record;
}

double number_field(const Record& record, std::size_t i, const std::string& file) {
  if (i >= record.fields.size()) {
    throw core::ParseError(file, record.line,
                           record.device + " " + record.kind + " record has " + std::to_string(record.fields.size()) +
                               " fields, needs at least " + std::to_string(i + 1));
  }
  const std::string& text = record.fields[i];
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) {
    throw core::ParseError(file, record.line, "field " + std::to_string(i + 1) + " '" + text + "' of " +
                                                  record.device + " " + record.kind + " is not a finite number");
  }
  return value;
}

namespace {

cv::Mat isometry_to_mat(const Eigen::Isometry3d& t) {
  cv::Mat m(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = t.matrix()(r, c);
  return m;
}

Eigen::Isometry3d mat_to_isometry(const cv::Mat& m, const std::string& file, const std::string& what) {
  if (m.rows != 4 || m.cols != 4 || m.type() != CV_64F) throw core::ParseError(file, 0, what + " must be a 4x4 matrix");
  Eigen::Isometry3d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m.at<double>(r, c);
  return t;
}

}  // namespace

void write_metadata(const std::filesystem::path& file, const RunMetadata& metadata) {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw core::ParseError(file.string(), 0, "cannot be written");
  fs << "format" << "activesense-run" << "format_version" << run_format_version;
  fs << "software_version" << metadata.software_version;
  fs << "lenses" << "[";
  for (const auto& [name, lens] : metadata.lenses) {
    fs << "{" << "device" << name;
    geometry::write_lens_fields(fs, lens);
    fs << "}";
  }
  fs << "]" << "heads" << "[";
  for (const auto& [name, head] : metadata.heads) {
    fs << "{" << "device" << name << "baseline_m" << head.baseline_m << "tilt_min_rad" << head.limits.tilt_min_rad
       << "tilt_max_rad" << head.limits.tilt_max_rad << "vergence_min_rad" << head.limits.vergence_min_rad
       << "vergence_max_rad" << head.limits.vergence_max_rad << "mount_left" << isometry_to_mat(head.mount_left)
       << "mount_right" << isometry_to_mat(head.mount_right) << "}";
  }
  fs << "]" << "configuration" << "{";
  for (const auto& [key, value] : metadata.configuration) fs << key << value;
  fs << "}";
}

RunMetadata read_metadata(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::exists(file)) throw core::ParseError(name, 0, "missing");
  RunMetadata metadata;
  try {
    cv::FileStorage fs(name, cv::FileStorage::READ);
    if (!fs.isOpened()) throw core::ParseError(name, 0, "cannot be opened");
    if (std::string(fs["format"]) != "activesense-run") throw core::ParseError(name, 0, "not an activesense-run file");
    if (int(fs["format_version"]) != run_format_version) {
      throw core::ParseError(name, 0, "format_version " + std::to_string(int(fs["format_version"])) +
                                          " is not supported (this library reads " +
                                          std::to_string(run_format_version) + ")");
    }
    metadata.software_version = std::string(fs["software_version"]);
    for (const auto& node : fs["lenses"]) {
      metadata.lenses.emplace(std::string(node["device"]), geometry::read_lens_fields(node, name));
    }
    for (const auto& node : fs["heads"]) {
      RunMetadata::HeadGeometry head;
      head.baseline_m = double(node["baseline_m"]);
      head.limits = {double(node["tilt_min_rad"]), double(node["tilt_max_rad"]), double(node["vergence_min_rad"]),
                     double(node["vergence_max_rad"])};
      cv::Mat left, right;
      node["mount_left"] >> left;
      node["mount_right"] >> right;
      head.mount_left = mat_to_isometry(left, name, "mount_left");
      head.mount_right = mat_to_isometry(right, name, "mount_right");
      if (!(head.baseline_m > 0.0)) throw core::ParseError(name, 0, "head baseline_m must be positive");
      metadata.heads.emplace(std::string(node["device"]), head);
    }
    const cv::FileNode configuration = fs["configuration"];
    for (auto it = configuration.begin(); it != configuration.end(); ++it) {
      metadata.configuration[(*it).name()] = std::string(*it);
    }
  } catch (const cv::Exception& e) {
    throw core::ParseError(name, 0, "malformed: " + e.msg);
  }
  return metadata;
}

}  // namespace activesense::replay
