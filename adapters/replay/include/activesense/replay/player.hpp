#pragma once
/// \file
/// Replaying a recorded run (issue #8): devices that implement the hw/ interfaces from a run
/// folder. Frames come back in the order and with the stamps they were recorded; readings are
/// looked up in the run by the stamp they are asked at (RunReader::reading()), each device on
/// its own; commands are compared with the recorded ones (and counted), not executed, and return
/// the status the real device returned.

#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "activesense/hw/base.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/hw/on_request.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/replay/run_format.hpp"

namespace activesense::replay {

/// How the commands given during replay compare with the recorded ones.
struct CommandComparison {
  std::size_t matched = 0;
  std::size_t mismatched = 0;  ///< same device and kind, other values
  std::size_t unrecorded = 0;  ///< the run has no further command of that kind for the device
  std::string first_mismatch;  ///< "run.log:<line>: recorded ..., replayed ..."
};

/// How many records of one kind a device left, by status, and the stretch of time they span.
struct RecordTally {
  std::map<hw::DeviceStatus, std::size_t> by_status;
  std::int64_t first_stamp_ns = 0, last_stamp_ns = 0;

  std::size_t count(hw::DeviceStatus status) const {
    const auto it = by_status.find(status);
    return it == by_status.end() ? 0 : it->second;
  }
  std::size_t total() const {
    std::size_t n = 0;
    for (const auto& [status, count] : by_status) n += count;
    return n;
  }
};

/// A parsed run folder. The constructor reads and checks run.log and metadata.yml completely:
/// every record's fields, and that every frame file exists; it throws core::ParseError with the
/// file, line and reason. A last line without its newline (a recorder that was killed) is
/// dropped and reported by incomplete_tail(). Not thread-safe.
class RunReader {
 public:
  explicit RunReader(const std::filesystem::path& folder);
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  const std::filesystem::path& folder() const { return folder_; }
  const RunMetadata& metadata() const { return metadata_; }
  bool incomplete_tail() const { return incomplete_tail_; }
  std::size_t record_count() const { return record_count_; }
  /// Every device's records by kind ({device, kind}, in name order), counted when the folder was read.
  const std::map<std::pair<std::string, std::string>, RecordTally>& tallies() const { return tallies_; }

  /// The next unread record of a device and kind, if any.
  std::optional<Record> next(const std::string& device, const std::string& kind);
  /// A device's recorded reading of `kind` ("state", "odometry") at `when` (hw::ReadingTime):
  /// - latest(): the next one in the order the run read them (a replay has no present of its
  ///   own), with the status the device returned then; end_of_stream after the last.
  /// - at(s): the first one recorded ok at or after s, if it was taken at most reading_tolerance
  ///   after s (a device answers s with a reading taken at s, interpolated, or, sampling on
  ///   request, shortly after it); not_yet, at once, when the run has none at or after s;
  ///   too_old when the first one after s was taken later than that (s precedes the run's
  ///   readings, or falls in a gap of them).
  /// Lookups at a stamp depend on nothing read before, of this device or another.
  hw::DeviceStatus reading(const std::string& device, const std::string& kind, hw::ReadingTime when, Record& record);
  /// How long after a stamp asked for a recorded reading may have been taken and still answer
  /// it: a device that samples on request answers stamps up to hw::on_request_tolerance old with
  /// a reading it takes then.
  std::chrono::nanoseconds reading_tolerance = 2 * hw::on_request_tolerance;
  /// Compares a replayed command with the next recorded one of its kind; returns the recorded
  /// status (or unsupported when nothing was recorded).
  hw::DeviceStatus compare_command(const std::string& device, const std::string& kind,
                                   const std::vector<std::string>& fields);
  const CommandComparison& commands() const { return commands_; }

  /// Decodes every frame; throws core::ParseError naming the first that cannot be decoded.
  void verify_frames() const;

  std::string log_file() const { return (folder_ / "run.log").string(); }

 private:
  std::filesystem::path folder_;
  RunMetadata metadata_;
  std::map<std::pair<std::string, std::string>, std::deque<Record>> queues_;
  std::map<std::pair<std::string, std::string>, std::vector<Record>> readings_;  // ok readings by stamp
  std::vector<Record> frames_;
  std::map<std::pair<std::string, std::string>, RecordTally> tallies_;
  std::size_t record_count_ = 0;
  bool incomplete_tail_ = false;
  CommandComparison commands_;
};

/// A recorded camera.
class ReplayCamera final : public hw::Camera {
 public:
  ReplayCamera(RunReader& run, std::string device) : run_(run), device_(std::move(device)) {}
  /// end_of_stream after the last frame; invalid_reading for a frame file that cannot be
  /// decoded (last_error() names it).
  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;
  const std::string& last_error() const { return last_error_; }

 private:
  RunReader& run_;
  std::string device_;
  std::string last_error_;
};

/// A recorded lens; its calibration comes from metadata.yml.
class ReplayLens final : public hw::Lens {
 public:
  /// Throws core::ParseError when metadata.yml has no calibration for `device`.
  ReplayLens(RunReader& run, std::string device);
  const geometry::ZoomLensModel<double>& calibration() const override { return calibration_; }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 private:
  RunReader& run_;
  std::string device_;
  geometry::ZoomLensModel<double> calibration_;
};

/// A recorded head; its geometry comes from metadata.yml.
class ReplayHead final : public hw::Head {
 public:
  /// Throws core::ParseError when metadata.yml has no geometry for `device`.
  ReplayHead(RunReader& run, std::string device);
  const geometry::StereoHead<double>& geometry() const override { return geometry_; }
  hw::DeviceStatus command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                           std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 private:
  RunReader& run_;
  std::string device_;
  geometry::StereoHead<double> geometry_;
};

/// A recorded base.
class ReplayBase final : public hw::Base {
 public:
  ReplayBase(RunReader& run, std::string device) : run_(run), device_(std::move(device)) {}
  hw::DeviceStatus command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                 std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus stop() noexcept override;

 private:
  RunReader& run_;
  std::string device_;
};

/// A recorded gripper.
class ReplayGripper final : public hw::Gripper {
 public:
  ReplayGripper(RunReader& run, std::string device) : run_(run), device_(std::move(device)) {}
  hw::DeviceStatus open(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus close(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lift(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lower(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::GripperState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 private:
  RunReader& run_;
  std::string device_;
};

/// A whole recorded robot read back: the devices RecordingRobot wrote, by their names in
/// `robot_device`, and a rig over the replayed cameras, lenses and head. Throws core::ParseError
/// when metadata.yml lacks a lens' calibration or the head's geometry. Holds a reference: the
/// run must outlive it.
class ReplayRobot {
 public:
  explicit ReplayRobot(RunReader& run, std::chrono::nanoseconds max_skew = std::chrono::milliseconds(5));
  ReplayRobot(const ReplayRobot&) = delete;
  ReplayRobot& operator=(const ReplayRobot&) = delete;

  /// Configures and activates every replayed device: ok, or the first failure.
  hw::DeviceStatus bring_up();
  hw::StereoRig& rig() { return rig_; }
  hw::Base& base() { return base_; }
  hw::Gripper& gripper() { return gripper_; }

 private:
  ReplayCamera left_, right_;
  ReplayLens left_lens_, right_lens_;
  ReplayHead head_;
  ReplayBase base_;
  ReplayGripper gripper_;
  hw::StereoRig rig_;
};

}  // namespace activesense::replay
