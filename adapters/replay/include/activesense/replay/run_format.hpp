#pragma once
/// \file
/// The recorded-run format, version 1 (docs/replay.md). A run is a folder:
///   metadata.yml   calibration (lens tables, head geometry), configuration, software version
///   run.log        one record per line, in the order the calls were made:
///                  <stamp_ns> <device> <kind> <status> <fields...>
///                  after a header line "# activesense-run 1"
///   frames/        every frame as a lossless PNG, named in its frame record
/// Numbers are printed with 17 significant digits, so that they read back bit-identically.
/// A reader accepts a log whose last line is incomplete (the recorder was killed) and stops
/// before it; any other malformed line is a core::ParseError with the file, line and reason.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/hw/status.hpp"

namespace activesense::replay {

inline constexpr int run_format_version = 1;
inline constexpr const char* run_log_header = "# activesense-run 1";

/// One line of run.log.
struct Record {
  std::int64_t stamp_ns = 0;
  std::string device;
  std::string kind;  ///< "frame", "state", "command", "odometry", ...
  hw::DeviceStatus status = hw::DeviceStatus::ok;
  std::vector<std::string> fields;
  std::size_t line = 0;  ///< where it was read (0 when not read from a file)
};

/// The names a whole robot's devices are recorded under (RecordingRobot) and replayed by
/// (ReplayRobot).
namespace robot_device {
inline constexpr const char* camera_left = "camera_left";
inline constexpr const char* camera_right = "camera_right";
inline constexpr const char* lens_left = "lens_left";
inline constexpr const char* lens_right = "lens_right";
inline constexpr const char* head = "head";
inline constexpr const char* base = "base";
inline constexpr const char* gripper = "gripper";
}  // namespace robot_device

/// What metadata.yml holds.
struct RunMetadata {
  std::string software_version;
  std::map<std::string, geometry::ZoomLensModel<double>> lenses;  ///< by device name
  struct HeadGeometry {
    double baseline_m = 0.0;
    geometry::HeadJointLimits<double> limits;
    Eigen::Isometry3d mount_left = Eigen::Isometry3d::Identity(), mount_right = Eigen::Isometry3d::Identity();
  };
  std::map<std::string, HeadGeometry> heads;  ///< by device name
  std::map<std::string, std::string> configuration;
};

/// A number with 17 significant digits (round-trips a double exactly).
std::string format_number(double value);
/// One record as a line (without the newline).
std::string format_record(const Record& record);
/// Parses one line; throws core::ParseError naming `file` and `line`.
Record parse_record(const std::string& text, const std::string& file, std::size_t line);
/// The status named by to_string(), if any.
std::optional<hw::DeviceStatus> parse_status(const std::string& text);
/// The i-th field of a record as a finite double; throws core::ParseError naming the record.
double number_field(const Record& record, std::size_t i, const std::string& file);

void write_metadata(const std::filesystem::path& file, const RunMetadata& metadata);
/// Throws core::ParseError for a missing or malformed file.
RunMetadata read_metadata(const std::filesystem::path& file);

}  // namespace activesense::replay
