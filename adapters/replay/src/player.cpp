#include "activesense/replay/player.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "activesense/core/error.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"

namespace activesense::replay {

using hw::DeviceStatus;
namespace fs = std::filesystem;

namespace {

// The fields an ok record of each kind carries (failed calls carry none), and which are
// numbers. Frame: sequence, file; lens state: position fx fy cx cy width height moving; ...
struct Schema {
  const char* kind;
  std::size_t fields;
  std::size_t numeric;  // leading numeric fields
};
constexpr Schema schemas[] = {
    {"frame", 2, 1},   {"command", 0, 0},  {"state", 0, 0}, {"odometry", 7, 7}, {"velocity", 3, 3},
    {"stop", 0, 0},     {"open", 0, 0},  {"close", 0, 0},    {"lift", 0, 0},
    {"lower", 0, 0},
};

// "state" and "command" have device-specific lengths: lens 8 / 1, head 4 / 5, gripper 5.
bool valid_length(const Record& r) {
  const std::size_t n = r.fields.size();
  if (r.kind == "state") return n == 8 || n == 4 || n == 5;
  if (r.kind == "command") return n == 1 || n == 5;
  for (const auto& s : schemas) {
    if (r.kind == s.kind) return n == s.fields;
  }
  return false;
}

bool known_kind(const std::string& kind) {
  for (const auto& s : schemas) {
    if (kind == s.kind) return true;
  }
  return false;
}

std::size_t numeric_fields(const Record& r) {
  if (r.kind == "state" && r.fields.size() == 5) return 4;  // the gripper's grip position may be "nan"
  if (r.kind == "state" || r.kind == "command") return r.fields.size();
  for (const auto& s : schemas) {
    if (r.kind == s.kind) return s.numeric;
  }
  return 0;
}

// A frame's sequence number: decimal digits only, within uint64.
bool parse_sequence(const std::string& text, std::uint64_t& sequence) {
  const char* end = text.data() + text.size();
  const auto [last, error] = std::from_chars(text.data(), end, sequence);
  return !text.empty() && error == std::errc() && last == end;
}

// A frame name confined to the run folder: relative, without "..", naming a regular file whose
// real path (symbolic links resolved) lies inside the folder's real path.
bool frame_inside(const fs::path& folder, const std::string& name) {
  const fs::path relative(name);
  if (name.empty() || relative.has_root_name() || relative.has_root_directory()) return false;
  for (const auto& part : relative) {
    if (part == "..") return false;
  }
  std::error_code error;
  const fs::path real_folder = fs::canonical(folder, error);
  if (error) return false;
  const fs::path real_frame = fs::canonical(folder / relative, error);
  if (error || !fs::is_regular_file(real_frame, error)) return false;
  const auto [f, r] = std::mismatch(real_folder.begin(), real_folder.end(), real_frame.begin(), real_frame.end());
  return f == real_folder.end();
}

// Whether `text` is a whole number in strtod's syntax, finite or not.
bool whole_number(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

// Whether an ok reading carries a number that is not finite (a device that reported nonsense,
// a NaN joint angle): it is kept as the device gave it and replayed as invalid_reading, so that
// the replay's ok readings stay finite and the run's outcome is the recorded one. The gripper's
// grip position may be "nan" by design and does not count.
bool nonfinite_reading(const Record& r) {
  if (r.status != DeviceStatus::ok || (r.kind != "state" && r.kind != "odometry")) return false;
  const std::size_t n = r.kind == "state" && r.fields.size() == 5 ? 4 : r.fields.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (whole_number(r.fields[i]) && !std::isfinite(std::strtod(r.fields[i].c_str(), nullptr))) return true;
  }
  return false;
}

// Every check a replay device relies on, made while reading, so that replaying cannot throw: a
// failed call's record carries no fields (or a command's arguments); an ok record has its kind's
// fields, numbers where numbers are due, a lens state positive focal lengths and an image size,
// a gripper state a grip position or "nan", a frame its sequence number and a file in the run; a
// reading with a non-finite number only that its fields are numbers (nonfinite_reading()).
void check_record(const Record& r, const fs::path& folder, const std::string& file) {
  if (!known_kind(r.kind)) throw core::ParseError(file, r.line, "unknown record kind '" + r.kind + "'");
  if (r.status != DeviceStatus::ok && r.fields.empty()) return;
  if (!valid_length(r)) {
    throw core::ParseError(file, r.line, r.device + " " + r.kind + " record has " + std::to_string(r.fields.size()) +
                                             " fields, which no device writes");
  }
  if (nonfinite_reading(r)) {
    for (std::size_t i = 0; i < r.fields.size(); ++i) {
      if (!whole_number(r.fields[i])) {
        throw core::ParseError(file, r.line, "field " + std::to_string(i + 1) + " '" + r.fields[i].substr(0, 40) +
                                                 "' of " + r.device + " " + r.kind + " is not a number");
      }
    }
    return;
  }
  for (std::size_t i = 0; i < numeric_fields(r); ++i) number_field(r, i, file);
  if (r.status != DeviceStatus::ok) return;
  if (r.kind == "state" && r.fields.size() == 5 && r.fields[4] != "nan") number_field(r, 4, file);
  if (r.kind == "state" && r.fields.size() == 8) {  // position fx fy cx cy width height moving
    if (!(number_field(r, 1, file) > 0.0) || !(number_field(r, 2, file) > 0.0)) {
      throw core::ParseError(file, r.line, r.device + " state: focal lengths must be positive");
    }
    for (const std::size_t i : {std::size_t(5), std::size_t(6)}) {
      const double side = number_field(r, i, file);
      if (side != std::floor(side) || side < 1 || side > geometry::max_lens_image_px) {
        throw core::ParseError(file, r.line, r.device + " state: image width and height must be integers in [1, " +
                                                 std::to_string(geometry::max_lens_image_px) + "]");
      }
    }
  }
  if (r.kind == "frame") {
    std::uint64_t sequence = 0;
    if (!parse_sequence(r.fields[0], sequence)) {
      throw core::ParseError(file, r.line, "frame sequence '" + r.fields[0] + "' is not an unsigned integer");
    }
    if (!frame_inside(folder, r.fields[1])) {
      throw core::ParseError(file, r.line, "frame file " + r.fields[1].substr(0, 80) +
                                               " is missing or not a file inside the run folder");
    }
  }
}

}  // namespace

RunReader::RunReader(const fs::path& folder) : folder_(folder) {
  metadata_ = read_metadata(folder_ / "metadata.yml");
  const std::string file = log_file();
  std::ifstream in(file, std::ios::binary);
  std::error_code error;
  if (!in) throw core::ParseError(file, 0, fs::exists(file, error) ? "cannot be opened" : "missing");
  const std::uintmax_t size = fs::file_size(file, error);
  if (error) throw core::ParseError(file, 0, "cannot be read: " + error.message());
  std::string text(std::size_t(size), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  std::size_t line = 0, begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    ++line;
    if (end == std::string::npos) {  // the recorder stopped in the middle of this line
      incomplete_tail_ = true;
      break;
    }
    const std::string content = text.substr(begin, end - begin);
    begin = end + 1;
    if (line == 1) {
      if (content != run_log_header) {
        throw core::ParseError(file, 1, "expected the header '" + std::string(run_log_header) + "', got '" +
                                            content.substr(0, 60) + "'");
      }
      continue;
    }
    if (content.empty() || content[0] == '#') continue;
    Record r = parse_record(content, file, line);
    check_record(r, folder_, file);
    if (r.kind == "frame" && r.status == DeviceStatus::ok) frames_.push_back(r);
    if ((r.kind == "state" || r.kind == "odometry") && r.status == DeviceStatus::ok) {
      readings_[{r.device, r.kind}].push_back(r);
    }
    RecordTally& tally = tallies_[{r.device, r.kind}];
    if (tally.by_status.empty()) tally.first_stamp_ns = tally.last_stamp_ns = r.stamp_ns;
    tally.first_stamp_ns = std::min(tally.first_stamp_ns, r.stamp_ns);
    tally.last_stamp_ns = std::max(tally.last_stamp_ns, r.stamp_ns);
    ++tally.by_status[r.status];
    queues_[{r.device, r.kind}].push_back(std::move(r));
    ++record_count_;
  }
  if (line == 0) throw core::ParseError(file, 0, "is empty");
  for (auto& [key, records] : readings_) {
    std::stable_sort(records.begin(), records.end(),
                     [](const Record& a, const Record& b) { return a.stamp_ns < b.stamp_ns; });
  }
}

std::optional<Record> RunReader::next(const std::string& device, const std::string& kind) {
  auto it = queues_.find({device, kind});
  if (it == queues_.end() || it->second.empty()) return std::nullopt;
  Record r = std::move(it->second.front());
  it->second.pop_front();
  return r;
}

DeviceStatus RunReader::reading(const std::string& device, const std::string& kind, hw::ReadingTime when,
                                Record& record) {
  if (!when.stamp()) {
    auto next_record = next(device, kind);
    if (!next_record) return DeviceStatus::end_of_stream;
    record = std::move(*next_record);
    return record.status;
  }
  const std::int64_t stamp = when.stamp()->ns();
  const auto found = readings_.find({device, kind});
  if (found == readings_.end()) return DeviceStatus::not_yet;
  const auto& records = found->second;
  const auto after = std::lower_bound(records.begin(), records.end(), stamp,
                                      [](const Record& r, std::int64_t s) { return r.stamp_ns < s; });
  if (after == records.end()) return DeviceStatus::not_yet;
  if (after->stamp_ns - stamp > reading_tolerance.count()) return DeviceStatus::too_old;
  record = *after;
  return DeviceStatus::ok;
}

DeviceStatus RunReader::compare_command(const std::string& device, const std::string& kind,
                                        const std::vector<std::string>& fields) {
  const auto recorded = next(device, kind);
  if (!recorded) {
    ++commands_.unrecorded;
    return DeviceStatus::unsupported;
  }
  if (recorded->fields == fields) {
    ++commands_.matched;
  } else {
    ++commands_.mismatched;
    if (commands_.first_mismatch.empty()) {
      std::string a, b;
      for (const auto& f : recorded->fields) a += ' ' + f;
      for (const auto& f : fields) b += ' ' + f;
      commands_.first_mismatch = log_file() + ":" + std::to_string(recorded->line) + ": " + device + " " + kind +
                                 " recorded" + a + ", replayed" + b;
    }
  }
  return recorded->status;
}

void RunReader::verify_frames() const {
  for (const auto& r : frames_) {
    if (cv::imread((folder_ / r.fields[1]).string(), cv::IMREAD_UNCHANGED).empty()) {
      throw core::ParseError(log_file(), r.line, "frame file " + r.fields[1] + " cannot be decoded");
    }
  }
}

// ---------------------------------------------------------------- devices

DeviceStatus ReplayCamera::grab(hw::Frame& frame, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  const auto r = run_.next(device_, "frame");
  if (!r) return DeviceStatus::end_of_stream;
  if (r->status != DeviceStatus::ok) return r->status;
  cv::Mat image = cv::imread((run_.folder() / r->fields[1]).string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    last_error_ = run_.log_file() + ":" + std::to_string(r->line) + ": frame file " + r->fields[1] +
                  " cannot be decoded";
    return DeviceStatus::invalid_reading;
  }
  frame.image = image;
  frame.stamp = core::Stamp(r->stamp_ns);
  parse_sequence(r->fields[0], frame.sequence);  // checked when the log was read
  return DeviceStatus::ok;
}

namespace {

const geometry::ZoomLensModel<double>& lens_of(const RunReader& run, const std::string& device) {
  const auto it = run.metadata().lenses.find(device);
  if (it == run.metadata().lenses.end()) {
    throw core::ParseError((run.folder() / "metadata.yml").string(), 0, "no lens calibration for '" + device + "'");
  }
  return it->second;
}

geometry::StereoHead<double> head_of(const RunReader& run, const std::string& device) {
  const auto it = run.metadata().heads.find(device);
  if (it == run.metadata().heads.end()) {
    throw core::ParseError((run.folder() / "metadata.yml").string(), 0, "no head geometry for '" + device + "'");
  }
  const auto& h = it->second;
  return geometry::StereoHead<double>(h.baseline_m, h.limits, h.mount_left, h.mount_right);
}

double number(const RunReader& run, const Record& r, std::size_t i) { return number_field(r, i, run.log_file()); }

}  // namespace

ReplayLens::ReplayLens(RunReader& run, std::string device)
    : run_(run), device_(std::move(device)), calibration_(lens_of(run_, device_)) {}

DeviceStatus ReplayLens::command_position(double position, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  return run_.compare_command(device_, "command", {format_number(position)});
}

DeviceStatus ReplayLens::read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  Record r;
  const DeviceStatus status = run_.reading(device_, "state", when, r);
  if (status != DeviceStatus::ok) return status;
  if (r.fields.size() != 8 || nonfinite_reading(r)) return DeviceStatus::invalid_reading;
  state.position = number(run_, r, 0);
  state.intrinsics = {number(run_, r, 1), number(run_, r, 2), number(run_, r, 3),
                      number(run_, r, 4), int(number(run_, r, 5)), int(number(run_, r, 6))};
  // The record keeps the intrinsics; the distortion is the recorded calibration's at the position.
  state.distortion = calibration_.distortion(calibration_.clamp_position(state.position));
  state.moving = number(run_, r, 7) != 0.0;
  state.stamp = core::Stamp(r.stamp_ns);
  return DeviceStatus::ok;
}

ReplayHead::ReplayHead(RunReader& run, std::string device)
    : run_(run), device_(std::move(device)), geometry_(head_of(run_, device_)) {}

DeviceStatus ReplayHead::command(const geometry::HeadJointState<double>& goal, const hw::HeadSpeeds& speeds,
                                 std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  return run_.compare_command(device_, "command",
                              {format_number(goal.tilt_rad), format_number(goal.vergence_left_rad),
                               format_number(goal.vergence_right_rad), format_number(speeds.tilt_rad_s),
                               format_number(speeds.vergence_rad_s)});
}

DeviceStatus ReplayHead::read_state(hw::HeadState& state, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  Record r;
  const DeviceStatus status = run_.reading(device_, "state", when, r);
  if (status != DeviceStatus::ok) return status;
  if (r.fields.size() != 4 || nonfinite_reading(r)) return DeviceStatus::invalid_reading;
  state.joints = {number(run_, r, 0), number(run_, r, 1), number(run_, r, 2)};
  state.moving = number(run_, r, 3) != 0.0;
  state.stamp = core::Stamp(r.stamp_ns);
  return DeviceStatus::ok;
}

DeviceStatus ReplayBase::command_velocity(const hw::BaseVelocity& v, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  return run_.compare_command(device_, "velocity",
                              {format_number(v.vx_m_s), format_number(v.vy_m_s), format_number(v.omega_rad_s)});
}

DeviceStatus ReplayBase::read_odometry(hw::Odometry& odometry, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  Record r;
  const DeviceStatus status = run_.reading(device_, "odometry", when, r);
  if (status != DeviceStatus::ok) return status;
  if (nonfinite_reading(r)) return DeviceStatus::invalid_reading;
  odometry.pose = {number(run_, r, 0), number(run_, r, 1), number(run_, r, 2)};
  odometry.velocity = {number(run_, r, 3), number(run_, r, 4), number(run_, r, 5)};
  odometry.moving = number(run_, r, 6) != 0.0;
  odometry.stamp = core::Stamp(r.stamp_ns);
  return DeviceStatus::ok;
}

DeviceStatus ReplayBase::stop() noexcept {
  try {
    run_.compare_command(device_, "stop", {});
  } catch (...) {
  }
  return DeviceStatus::ok;
}

DeviceStatus ReplayGripper::open(std::chrono::nanoseconds) {
  return active() ? run_.compare_command(device_, "open", {}) : DeviceStatus::not_active;
}
DeviceStatus ReplayGripper::close(std::chrono::nanoseconds) {
  return active() ? run_.compare_command(device_, "close", {}) : DeviceStatus::not_active;
}
DeviceStatus ReplayGripper::lift(std::chrono::nanoseconds) {
  return active() ? run_.compare_command(device_, "lift", {}) : DeviceStatus::not_active;
}
DeviceStatus ReplayGripper::lower(std::chrono::nanoseconds) {
  return active() ? run_.compare_command(device_, "lower", {}) : DeviceStatus::not_active;
}

DeviceStatus ReplayGripper::read_state(hw::GripperState& state, hw::ReadingTime when, std::chrono::nanoseconds) {
  if (!active()) return DeviceStatus::not_active;
  Record r;
  const DeviceStatus status = run_.reading(device_, "state", when, r);
  if (status != DeviceStatus::ok) return status;
  if (r.fields.size() != 5 || nonfinite_reading(r)) return DeviceStatus::invalid_reading;
  state.closed = number(run_, r, 0) != 0.0;
  state.lifted = number(run_, r, 1) != 0.0;
  state.holding = number(run_, r, 2) != 0.0;
  state.busy = number(run_, r, 3) != 0.0;
  state.grip_position_m = r.fields[4] == "nan" ? std::numeric_limits<double>::quiet_NaN() : number(run_, r, 4);
  state.stamp = core::Stamp(r.stamp_ns);
  return DeviceStatus::ok;
}

// ---------------------------------------------------------------- robot

ReplayRobot::ReplayRobot(RunReader& run, std::chrono::nanoseconds max_skew)
    : left_(run, robot_device::camera_left), right_(run, robot_device::camera_right),
      left_lens_(run, robot_device::lens_left), right_lens_(run, robot_device::lens_right),
      head_(run, robot_device::head), base_(run, robot_device::base), gripper_(run, robot_device::gripper),
      rig_(left_, right_, left_lens_, right_lens_, head_, max_skew) {}

DeviceStatus ReplayRobot::bring_up() {
  for (hw::Device* device : std::initializer_list<hw::Device*>{&left_, &right_, &left_lens_, &right_lens_, &head_,
                                                              &base_, &gripper_}) {
    const DeviceStatus status = hw::bring_up(*device);
    if (status != DeviceStatus::ok) return status;
  }
  return DeviceStatus::ok;
}

}  // namespace activesense::replay
