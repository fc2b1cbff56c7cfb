#include "activesense/replay/run_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <system_error>
#include <sstream>

#include "activesense/core/error.hpp"
#include "activesense/core/yaml_file.hpp"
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

std::vector<double> isometry_rows(const Eigen::Isometry3d& t) {
  std::vector<double> rows;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows.push_back(t.matrix()(r, c));
  return rows;
}

// A camera mount: a rigid transform, its rotation orthonormal with determinant 1 (to 1e-6, what a
// calibration's rotation keeps) and its last row 0 0 0 1.
Eigen::Isometry3d read_isometry(const YAML::Node& node, const core::FileKey& key, const std::string& what) {
  const core::FileMatrix m = key.matrix(node, what, core::FileMatrixElement::f64, 4);
  if (m.rows != 4) key.fail(what, "must be a 4x4 matrix");
  Eigen::Isometry3d t;
  t.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m.data.data());
  const Eigen::Matrix3d rotation = t.linear();
  const bool rigid = t.matrix().allFinite() && t.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1) &&
                     (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6 &&
                     std::fabs(rotation.determinant() - 1.0) <= 1e-6;
  if (!rigid) key.fail(what, "must be a rigid transform (an orthonormal rotation, last row 0 0 0 1)");
  return t;
}

}  // namespace

void write_metadata(const std::filesystem::path& file, const RunMetadata& metadata) {
  YAML::Emitter out;
  // Strings double-quoted, so that a device named "1" reads back as a string, numbers plain.
  const auto text = [&](const std::string& key, const std::string& value) {
    out << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value;
  };
  const auto number = [&](const char* key, double value) {
    out << YAML::Key << key << YAML::Value << core::yaml_number(value);
  };
  const auto mount = [&](const char* key, const Eigen::Isometry3d& t) {
    out << YAML::Key << key << YAML::Value;
    core::emit_matrix(out, 4, 4, core::FileMatrixElement::f64, isometry_rows(t));
  };
  out << YAML::BeginMap;
  text("format", "activesense-run");
  out << YAML::Key << "format_version" << YAML::Value << run_format_version;
  text("software_version", metadata.software_version);
  out << YAML::Key << "lenses" << YAML::Value << YAML::BeginSeq;
  for (const auto& [name, lens] : metadata.lenses) {
    out << YAML::BeginMap;
    text("device", name);
    geometry::write_lens_fields(out, lens);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "heads" << YAML::Value << YAML::BeginSeq;
  for (const auto& [name, head] : metadata.heads) {
    out << YAML::BeginMap;
    text("device", name);
    number("baseline_m", head.baseline_m);
    number("tilt_min_rad", head.limits.tilt_min_rad);
    number("tilt_max_rad", head.limits.tilt_max_rad);
    number("vergence_min_rad", head.limits.vergence_min_rad);
    number("vergence_max_rad", head.limits.vergence_max_rad);
    mount("mount_left", head.mount_left);
    mount("mount_right", head.mount_right);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "configuration" << YAML::Value;
  core::emit_string_map(out, metadata.configuration);
  out << YAML::EndMap;
  core::write_yaml_file(file.string(), out);
}

RunMetadata read_metadata(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code error;
  if (!std::filesystem::exists(file, error)) throw core::ParseError(name, 0, "missing");
  return core::read_yaml_file(name, [&](const YAML::Node& root) {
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
    std::size_t i = 0;
    for (const auto& node : key.sequence_or_none(root, "lenses")) {
      const core::FileKey lens{name, "lenses[" + std::to_string(i++) + "]."};
      const std::string device = lens.text(node, "device", true);
      if (!metadata.lenses.emplace(device, geometry::read_lens_fields(node, name, lens.where)).second) {
        lens.fail("device", "'" + device + "' is listed twice");
      }
    }
    i = 0;
    for (const auto& node : key.sequence_or_none(root, "heads")) {
      const core::FileKey at{name, "heads[" + std::to_string(i++) + "]."};
      const std::string device = at.text(node, "device", true);
      RunMetadata::HeadGeometry head;
      head.baseline_m = at.finite(node, "baseline_m");
      head.limits = {at.finite(node, "tilt_min_rad"), at.finite(node, "tilt_max_rad"),
                     at.finite(node, "vergence_min_rad"),
                     at.finite(node, "vergence_max_rad")};
      head.mount_left = read_isometry(node, at, "mount_left");
      head.mount_right = read_isometry(node, at, "mount_right");
      try {  // what ReplayHead will build: refused here, with the file, not later
        geometry::StereoHead<double> check(head.baseline_m, head.limits, head.mount_left, head.mount_right);
      } catch (const core::InvalidArgument& e) {
        throw core::ParseError(name, 0, at.where + "head geometry: " + e.what());
      }
      if (!metadata.heads.emplace(device, head).second) at.fail("device", "'" + device + "' is listed twice");
    }
    if (key.has(root, "configuration")) metadata.configuration = key.string_map(root["configuration"], "configuration");
    return metadata;
  });
}

}  // namespace activesense::replay
