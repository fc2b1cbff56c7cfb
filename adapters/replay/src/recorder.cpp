#include "activesense/replay/recorder.hpp"

#include <cstdio>
#include <initializer_list>

#include <opencv2/imgcodecs.hpp>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/version.hpp"

namespace activesense::replay {

using hw::DeviceStatus;
namespace fs = std::filesystem;

namespace {

std::string flag(bool value) { return value ? "1" : "0"; }

void require_device_name(const std::string& device) {
  core::require(!device.empty() && device.find_first_of(" \t\r\n") == std::string::npos, "device name",
                int(device.size()), "must be non-empty without whitespace");
}

// Records a read: the reading's stamp and fields() when ok; a failed read at the stamp asked
// at (latest(): the latest stamp seen, -1).
template <typename Fields>
DeviceStatus record_reading(RunWriter& writer, const std::string& device, hw::ReadingTime when,
                            DeviceStatus status, core::Stamp stamp, const char* kind, Fields fields) {
  Record r{when.stamp() ? when.stamp()->ns() : -1, device, kind, status, {}, 0};
  if (status == DeviceStatus::ok) {
    r.stamp_ns = stamp.ns();
    r.fields = fields();
  }
  writer.write(std::move(r));
  return status;
}

// A device that is already active (brought up before it was wrapped) stays as it is.
DeviceStatus configure_inner(hw::Device& inner) {
  return inner.lifecycle_state() == hw::LifecycleState::unconfigured ? inner.configure() : DeviceStatus::ok;
}

}  // namespace

RunWriter::RunWriter(const fs::path& folder, std::map<std::string, std::string> configuration) : folder_(folder) {
  std::error_code error;
  if (fs::exists(folder_) && !fs::is_empty(folder_)) {
    throw core::ParseError(folder_.string(), 0, "exists and is not empty; a run is written to a new folder");
  }
  fs::create_directories(folder_ / "frames", error);
  if (error) throw core::ParseError(folder_.string(), 0, "cannot be created: " + error.message());
  metadata_.software_version = version_string();
  metadata_.configuration = std::move(configuration);
  write_metadata(folder_ / "metadata.yml", metadata_);
  log_.open(folder_ / "run.log");
  if (!log_) throw core::ParseError((folder_ / "run.log").string(), 0, "cannot be written");
  log_ << run_log_header << '\n' << std::flush;
}

void RunWriter::add_lens(const std::string& device, const geometry::ZoomLensModel<double>& lens) {
  require_device_name(device);
  metadata_.lenses.insert_or_assign(device, lens);
  write_metadata(folder_ / "metadata.yml", metadata_);
}

void RunWriter::add_head(const std::string& device, const geometry::StereoHead<double>& head) {
  require_device_name(device);
  metadata_.heads.insert_or_assign(device, RunMetadata::HeadGeometry{head.baseline_m(), head.limits(),
                                                                     head.mount(geometry::Side::left),
                                                                     head.mount(geometry::Side::right)});
  write_metadata(folder_ / "metadata.yml", metadata_);
}

void RunWriter::write(Record record) {
  if (record.stamp_ns < 0) record.stamp_ns = clock_ns_;
  clock_ns_ = std::max(clock_ns_, record.stamp_ns);
  log_ << format_record(record) << '\n' << std::flush;
}

std::string RunWriter::write_frame(const std::string& device, std::uint64_t sequence, const cv::Mat& image) {
  char name[128];
  std::snprintf(name, sizeof name, "frames/%s_%08llu.png", device.c_str(), static_cast<unsigned long long>(sequence));
  if (!cv::imwrite((folder_ / name).string(), image)) {
    throw core::ParseError((folder_ / name).string(), 0, "cannot be written");
  }
  return name;
}

// ---------------------------------------------------------------- camera

RecordingCamera::RecordingCamera(hw::Camera& inner, RunWriter& writer, std::string device)
    : inner_(inner), writer_(writer), device_(std::move(device)) {
  require_device_name(device_);
}

DeviceStatus RecordingCamera::on_configure() { return configure_inner(inner_); }

DeviceStatus RecordingCamera::grab(hw::Frame& frame, std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.grab(frame, timeout);
  Record r{-1, device_, "frame", status, {}, 0};
  if (status == DeviceStatus::ok) {
    r.stamp_ns = frame.stamp.ns();
    r.fields = {std::to_string(frame.sequence), writer_.write_frame(device_, frame.sequence, frame.image)};
  }
  writer_.write(std::move(r));
  return status;
}

// ---------------------------------------------------------------- lens

RecordingLens::RecordingLens(hw::Lens& inner, RunWriter& writer, std::string device)
    : inner_(inner), writer_(writer), device_(std::move(device)) {
  require_device_name(device_);
  writer_.add_lens(device_, inner_.calibration());
}

DeviceStatus RecordingLens::on_configure() { return configure_inner(inner_); }

DeviceStatus RecordingLens::command_position(double position, std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.command_position(position, timeout);
  writer_.write({-1, device_, "command", status, {format_number(position)}, 0});
  return status;
}

DeviceStatus RecordingLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.read_state(state, when, timeout);
  return record_reading(writer_, device_, when, status, state.stamp, "state", [&] {
    const auto& k = state.intrinsics;
    return std::vector<std::string>{format_number(state.position), format_number(k.fx),   format_number(k.fy),
                                    format_number(k.cx),          format_number(k.cy),   std::to_string(k.width),
                                    std::to_string(k.height),     flag(state.moving)};
  });
}

// ---------------------------------------------------------------- head

RecordingHead::RecordingHead(hw::Head& inner, RunWriter& writer, std::string device)
    : inner_(inner), writer_(writer), device_(std::move(device)) {
  require_device_name(device_);
  writer_.add_head(device_, inner_.geometry());
}

DeviceStatus RecordingHead::on_configure() { return configure_inner(inner_); }

DeviceStatus RecordingHead::command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                                    std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.command(goal, speeds, timeout);
  writer_.write({-1, device_, "command", status,
                 {format_number(goal.tilt_rad), format_number(goal.vergence_left_rad),
                  format_number(goal.vergence_right_rad), format_number(speeds.tilt_rad_s),
                  format_number(speeds.vergence_rad_s)},
                 0});
  return status;
}

DeviceStatus RecordingHead::read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.read_state(state, when, timeout);
  return record_reading(writer_, device_, when, status, state.stamp, "state", [&] {
    return std::vector<std::string>{format_number(state.joints.tilt_rad), format_number(state.joints.vergence_left_rad),
                                    format_number(state.joints.vergence_right_rad), flag(state.moving)};
  });
}

// ---------------------------------------------------------------- base

RecordingBase::RecordingBase(hw::Base& inner, RunWriter& writer, std::string device)
    : inner_(inner), writer_(writer), device_(std::move(device)) {
  require_device_name(device_);
}

DeviceStatus RecordingBase::on_configure() { return configure_inner(inner_); }

DeviceStatus RecordingBase::command_velocity(const hw::BaseVelocity& v, std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.command_velocity(v, timeout);
  writer_.write({-1, device_, "velocity", status,
                 {format_number(v.vx_m_s), format_number(v.vy_m_s), format_number(v.omega_rad_s)}, 0});
  return status;
}

DeviceStatus RecordingBase::read_odometry(hw::Odometry& odometry, hw::ReadingTime when,
                                          std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.read_odometry(odometry, when, timeout);
  return record_reading(writer_, device_, when, status, odometry.stamp, "odometry", [&] {
    const auto& p = odometry.pose;
    const auto& v = odometry.velocity;
    return std::vector<std::string>{format_number(p.x_m),    format_number(p.y_m),    format_number(p.yaw_rad),
                                    format_number(v.vx_m_s), format_number(v.vy_m_s), format_number(v.omega_rad_s),
                                    flag(odometry.moving)};
  });
}

DeviceStatus RecordingBase::stop() noexcept {
  const DeviceStatus status = inner_.stop();
  try {
    writer_.write({-1, device_, "stop", status, {}, 0});
  } catch (...) {
    // The stop reached the base; a log that cannot be written must not hide that.
  }
  return status;
}

// ---------------------------------------------------------------- gripper

RecordingGripper::RecordingGripper(hw::Gripper& inner, RunWriter& writer, std::string device)
    : inner_(inner), writer_(writer), device_(std::move(device)) {
  require_device_name(device_);
}

DeviceStatus RecordingGripper::on_configure() { return configure_inner(inner_); }

DeviceStatus RecordingGripper::record(const char* kind, DeviceStatus status) {
  writer_.write({-1, device_, kind, status, {}, 0});
  return status;
}

DeviceStatus RecordingGripper::open(std::chrono::nanoseconds t) {
  return active() ? record("open", inner_.open(t)) : DeviceStatus::not_active;
}
DeviceStatus RecordingGripper::close(std::chrono::nanoseconds t) {
  return active() ? record("close", inner_.close(t)) : DeviceStatus::not_active;
}
DeviceStatus RecordingGripper::lift(std::chrono::nanoseconds t) {
  return active() ? record("lift", inner_.lift(t)) : DeviceStatus::not_active;
}
DeviceStatus RecordingGripper::lower(std::chrono::nanoseconds t) {
  return active() ? record("lower", inner_.lower(t)) : DeviceStatus::not_active;
}

DeviceStatus RecordingGripper::read_state(hw::GripperState& state, hw::ReadingTime when,
                                          std::chrono::nanoseconds timeout) {
  if (!active()) return DeviceStatus::not_active;
  const DeviceStatus status = inner_.read_state(state, when, timeout);
  return record_reading(writer_, device_, when, status, state.stamp, "state", [&] {
    return std::vector<std::string>{flag(state.closed), flag(state.lifted), flag(state.holding), flag(state.busy),
                                    std::isfinite(state.grip_position_m) ? format_number(state.grip_position_m)
                                                                         : "nan"};
  });
}

// ---------------------------------------------------------------- robot

RecordingRobot::RecordingRobot(hw::StereoRig& rig, hw::Base& base, hw::Gripper& gripper, RunWriter& writer)
    : left_(rig.left_camera(), writer, robot_device::camera_left),
      right_(rig.right_camera(), writer, robot_device::camera_right),
      left_lens_(rig.left_lens(), writer, robot_device::lens_left),
      right_lens_(rig.right_lens(), writer, robot_device::lens_right), head_(rig.head(), writer, robot_device::head),
      base_(base, writer, robot_device::base), gripper_(gripper, writer, robot_device::gripper),
      rig_(left_, right_, left_lens_, right_lens_, head_, rig.max_skew()) {}

DeviceStatus RecordingRobot::bring_up() {
  for (hw::Device* device : std::initializer_list<hw::Device*>{&left_, &right_, &left_lens_, &right_lens_, &head_,
                                                              &base_, &gripper_}) {
    if (device->lifecycle_state() == hw::LifecycleState::active) continue;
    const DeviceStatus status = hw::bring_up(*device);
    if (status != DeviceStatus::ok) return status;
  }
  return DeviceStatus::ok;
}

}  // namespace activesense::replay
