#include "activesense/replay/run_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <system_error>
#include <sstream>

#include <opencv2/core.hpp>

#include "activesense/core/error.hpp"
#include "activesense/core/file_storage.hpp"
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

// A camera mount: a rigid transform, its rotation orthonormal with determinant 1 (to 1e-6, what a
// calibration's rotation keeps) and its last row 0 0 0 1.
Eigen::Isometry3d mat_to_isometry(const cv::Mat& m, const core::FileKey& key, const std::string& what) {
  if (m.rows != 4 || m.cols != 4) key.fail(what, "must be a 4x4 matrix");
  Eigen::Isometry3d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m.at<double>(r, c);
  const Eigen::Matrix3d rotation = t.linear();
  const bool rigid = t.matrix().allFinite() && t.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1) &&
                     (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6 &&
                     std::fabs(rotation.determinant() - 1.0) <= 1e-6;
  if (!rigid) key.fail(what, "must be a rigid transform (an orthonormal rotation, last row 0 0 0 1)");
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
  std::error_code error;
  if (!std::filesystem::exists(file, error)) throw core::ParseError(name, 0, "missing");
  return core::read_file_storage(name, [&](cv::FileStorage& fs) {
    const cv::FileNode root = fs.root();
    const core::FileKey key{name, ""};
    if (key.text(root, "format") != "activesense-run") throw core::ParseError(name, 0, "not an activesense-run file");
    const int version = key.integer(root, "format_version", std::numeric_limits<int>::min(),
                                    std::numeric_limits<int>::max());
    if (version != run_format_version) {
      throw core::ParseError(name, 0, "format_version " + std::to_string(version) +
                                          " is not supported (this library reads " +
                                          std::to_string(run_format_version) + ")");
    }
    RunMetadata metadata;
    metadata.software_version = key.text(root, "software_version");
    const auto sequence = [&](const char* what) {
      const cv::FileNode node = root[what];
      if (!node.empty() && !node.isSeq()) key.fail(what, "must be a sequence");
      return node;
    };
    std::size_t i = 0;
    for (const auto& node : sequence("lenses")) {
      const core::FileKey lens{name, "lenses[" + std::to_string(i++) + "]."};
      const std::string device = lens.text(node, "device", true);
      if (!metadata.lenses.emplace(device, geometry::read_lens_fields(node, name, lens.where)).second) {
        lens.fail("device", "'" + device + "' is listed twice");
      }
    }
    i = 0;
    for (const auto& node : sequence("heads")) {
      const core::FileKey at{name, "heads[" + std::to_string(i++) + "]."};
      const std::string device = at.text(node, "device", true);
      RunMetadata::HeadGeometry head;
      head.baseline_m = at.finite(node, "baseline_m");
      head.limits = {at.finite(node, "tilt_min_rad"), at.finite(node, "tilt_max_rad"),
                     at.finite(node, "vergence_min_rad"),
                     at.finite(node, "vergence_max_rad")};
      head.mount_left = mat_to_isometry(at.matrix(node, "mount_left", CV_64F, 4), at, "mount_left");
      head.mount_right = mat_to_isometry(at.matrix(node, "mount_right", CV_64F, 4), at, "mount_right");
      try {  // what ReplayHead will build: refused here, with the file, not later
        geometry::StereoHead<double> check(head.baseline_m, head.limits, head.mount_left, head.mount_right);
      } catch (const core::InvalidArgument& e) {
        throw core::ParseError(name, 0, at.where + "head geometry: " + e.what());
      }
      if (!metadata.heads.emplace(device, head).second) at.fail("device", "'" + device + "' is listed twice");
    }
    const cv::FileNode configuration = root["configuration"];
    if (!configuration.empty() && !configuration.isMap()) key.fail("configuration", "must be a map");
    for (auto it = configuration.begin(); it != configuration.end(); ++it) {
      if (!(*it).isString()) key.fail("configuration." + (*it).name(), "must be a string");
      metadata.configuration[(*it).name()] = std::string(*it);
    }
    return metadata;
  });
}

}  // namespace activesense::replay
