#pragma once
/// \file
/// Recording a run (issue #8): wrappers around any hw/ devices that forward every call and
/// write it, with its result, to a run folder (format in run_format.hpp and docs/replay.md).
/// Each record is flushed as it is written, so a recorder that is killed leaves a run that is
/// readable up to its last complete record. A reading is recorded as the device gave it, at its
/// own stamp; a failed one (too_old, not_yet, ...) at the stamp it was asked at (for latest():
/// the latest stamp seen).

#include <filesystem>
#include <fstream>
#include <string>

#include "activesense/hw/base.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/hw/stereo_rig.hpp"
#include "activesense/replay/run_format.hpp"

namespace activesense::replay {

/// Writes one run folder. Not thread-safe: the devices of one run share it from one thread.
class RunWriter {
 public:
  /// Creates `folder` (which must not exist yet, or be empty) with frames/, metadata.yml and
  /// run.log. Throws core::ParseError when it cannot be written.
  explicit RunWriter(const std::filesystem::path& folder, std::map<std::string, std::string> configuration = {});
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// Adds a device's calibration to metadata.yml (rewritten).
  void add_lens(const std::string& device, const geometry::ZoomLensModel<double>& lens);
  void add_head(const std::string& device, const geometry::StereoHead<double>& head);

  /// Appends a record; a stamp of -1 means "the latest stamp seen" (for commands).
  void write(Record record);
  /// Saves a frame as PNG; returns its path relative to the folder.
  std::string write_frame(const std::string& device, std::uint64_t sequence, const cv::Mat& image);

  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  RunMetadata metadata_;
  std::ofstream log_;
  std::int64_t clock_ns_ = 0;
};

/// Records every frame a camera delivers.
class RecordingCamera final : public hw::Camera {
 public:
  RecordingCamera(hw::Camera& inner, RunWriter& writer, std::string device);
  hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override { return inner_.activate(); }
  hw::DeviceStatus on_deactivate() override { return inner_.deactivate(); }

 private:
  hw::Camera& inner_;
  RunWriter& writer_;
  std::string device_;
};

/// Records a lens' commands and readings; its calibration goes to metadata.yml.
class RecordingLens final : public hw::Lens {
 public:
  RecordingLens(hw::Lens& inner, RunWriter& writer, std::string device);
  const geometry::ZoomLensModel<double>& calibration() const override { return inner_.calibration(); }
  double max_speed() const override { return inner_.max_speed(); }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override { return inner_.activate(); }
  hw::DeviceStatus on_deactivate() override { return inner_.deactivate(); }

 private:
  hw::Lens& inner_;
  RunWriter& writer_;
  std::string device_;
};

/// Records a head's commands and readings; its geometry goes to metadata.yml.
class RecordingHead final : public hw::Head {
 public:
  RecordingHead(hw::Head& inner, RunWriter& writer, std::string device);
  const geometry::StereoHead<double>& geometry() const override { return inner_.geometry(); }
  hw::DeviceStatus command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                           std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override { return inner_.activate(); }
  hw::DeviceStatus on_deactivate() override { return inner_.deactivate(); }

 private:
  hw::Head& inner_;
  RunWriter& writer_;
  std::string device_;
};

/// Records a base's commands and odometry.
class RecordingBase final : public hw::Base {
 public:
  RecordingBase(hw::Base& inner, RunWriter& writer, std::string device);
  hw::DeviceStatus command_velocity(const hw::BaseVelocity& velocity, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                 std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus stop() noexcept override;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override { return inner_.activate(); }
  hw::DeviceStatus on_deactivate() override { return inner_.deactivate(); }

 private:
  hw::Base& inner_;
  RunWriter& writer_;
  std::string device_;
};

/// Records a gripper's commands and states.
class RecordingGripper final : public hw::Gripper {
 public:
  RecordingGripper(hw::Gripper& inner, RunWriter& writer, std::string device);
  hw::DeviceStatus open(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus close(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lift(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus lower(std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_state(hw::GripperState& state, hw::ReadingTime when,
                              std::chrono::nanoseconds timeout) override;

 protected:
  hw::DeviceStatus on_configure() override;
  hw::DeviceStatus on_activate() override { return inner_.activate(); }
  hw::DeviceStatus on_deactivate() override { return inner_.deactivate(); }

 private:
  hw::DeviceStatus record(const char* kind, hw::DeviceStatus status);
  hw::Gripper& inner_;
  RunWriter& writer_;
  std::string device_;
};

/// A whole robot recorded into one run folder: the rig's cameras, lenses and head, the base and
/// the gripper, each wrapped under its name in `robot_device`, and a rig over the recorded
/// devices that pairs frames as the original rig does (its max_skew). Give rig(), base() and
/// gripper() to the task (task::TaskDevices) in place of the originals; ReplayRobot reads the
/// folder back. Holds references: the devices and the writer must outlive it.
class RecordingRobot {
 public:
  RecordingRobot(hw::StereoRig& rig, hw::Base& base, hw::Gripper& gripper, RunWriter& writer);
  RecordingRobot(const RecordingRobot&) = delete;
  RecordingRobot& operator=(const RecordingRobot&) = delete;

  /// Configures and activates every recorded device (a device already active stays as it is):
  /// ok, or the first failure.
  hw::DeviceStatus bring_up();
  hw::StereoRig& rig() { return rig_; }
  hw::Base& base() { return base_; }
  hw::Gripper& gripper() { return gripper_; }

 private:
  RecordingCamera left_, right_;
  RecordingLens left_lens_, right_lens_;
  RecordingHead head_;
  RecordingBase base_;
  RecordingGripper gripper_;
  hw::StereoRig rig_;
};

}  // namespace activesense::replay
