// Record and replay: a simulated run written through the recording devices and read back
// through the replay devices gives bit-identical tracker and EKF output; both keep the reading
// contract; malformed runs are rejected with the file, the line and the reason; a half-written
// run reads up to its last complete record.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <unistd.h>

#include "activesense/replay/player.hpp"
#include "activesense/replay/recorder.hpp"
#include "activesense/sim/devices.hpp"
#include "support/sim_contract.hpp"
#include "support/tracked_run.hpp"

namespace as = activesense;
namespace fs = std::filesystem;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

using as::test::Estimate;
using as::test::Scenario;
using as::test::track;

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("activesense_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  return folder;
}

struct Recording {
  as::replay::RunWriter writer;
  as::replay::RecordingRobot robot;
  Recording(const fs::path& folder, as::sim::SimRobot& sim)
      : writer(folder, {{"purpose", "test"}}), robot(sim.rig(), sim.base(), sim.gripper(), writer) {
    REQUIRE(robot.bring_up() == DeviceStatus::ok);
  }
};

struct Replay {
  as::replay::RunReader run;
  as::replay::ReplayRobot robot{run, 1ms};
  as::hw::StereoRig& rig = robot.rig();
  explicit Replay(const fs::path& folder) : run(folder) { REQUIRE(robot.bring_up() == DeviceStatus::ok); }
};

// One recorded run shared by the tests (recording writes PNGs: do it once).
const fs::path& recorded_run(std::vector<Estimate>* live = nullptr) {
  static const fs::path folder = fresh_folder("run");
  static std::vector<Estimate> estimates;
  static bool done = false;
  if (!done) {
    Scenario scenario;
    Recording recording(folder, scenario.robot);
    estimates = track(recording.robot.rig(), recording.robot.rig().head(), scenario.left_region, scenario.right_region, 20);
    done = true;
  }
  if (live) *live = estimates;
  return folder;
}

void copy_run(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines, bool last_newline = true) {
  std::ofstream out(file, std::ios::trunc);
  for (std::size_t i = 0; i < lines.size(); ++i) out << lines[i] << (i + 1 < lines.size() || last_newline ? "\n" : "");
}

// A recording wrapper, configured, over a moving robot's device of its kind (already active).
template <typename Interface, typename Recording>
class RecordingFixture final : public as::test::MovingRobot, public as::test::ContractFixture<Interface> {
 public:
  template <typename Probe>
  RecordingFixture(Probe probe, const std::string& name)
      : writer_(fresh_folder("contract_" + name)), device_(probe(robot), writer_, name) {
    REQUIRE(device_.configure() == DeviceStatus::ok);
    as::test::expect_world_readings<Interface>(*this, probe(robot), robot.world());
  }
  ~RecordingFixture() override { fs::remove_all(writer_.folder()); }
  Interface& device() override { return device_; }
  const fs::path& folder() const { return writer_.folder(); }

 private:
  as::replay::RunWriter writer_;
  Recording device_;
};

template <typename Interface, typename Recording, typename Probe>
void check_recording(Probe probe, const std::string& name, const std::string& kind) {
  RecordingFixture<Interface, Recording> fixture(probe, name);
  as::test::check_reading_contract(fixture);
  // A failed read is recorded at the stamp it was asked at, with its status.
  const auto lines = lines_of(fixture.folder() / "run.log");
  const auto recorded = [&](as::core::Stamp stamp, DeviceStatus status) {
    const std::string line = std::to_string(stamp.ns()) + " " + name + " " + kind + " " + as::hw::to_string(status);
    return std::find(lines.begin(), lines.end(), line) != lines.end();
  };
  CHECK(recorded(fixture.too_old, DeviceStatus::too_old));
  CHECK(recorded(fixture.ahead, DeviceStatus::not_yet));
}

// Readings of a moving robot's head, left lens, gripper and base, each read at the stamp of
// eight frames in turn through the recording devices: the run the replay devices are checked on.
struct RecordedReadings {
  fs::path folder = fresh_folder("readings");
  std::vector<as::core::Stamp> stamps;
  std::map<std::string, std::vector<double>> keys;  // key_of() each reading, by device
  RecordedReadings() {
    as::test::MovingRobot moving;
    auto& robot = moving.robot;
    as::replay::RunWriter writer(folder);
    as::replay::RecordingHead head(robot.head(), writer, "head");
    as::replay::RecordingLens lens(robot.left_lens(), writer, "lens");
    as::replay::RecordingGripper gripper(robot.gripper(), writer, "gripper");
    as::replay::RecordingBase base(robot.base(), writer, "base");
    for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&head, &lens, &gripper, &base}) {
      REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
    }
    REQUIRE(head.command({0.2, -0.05, 0.05}, {0.2, 0.0}, 10ms) == DeviceStatus::ok);
    as::hw::Frame frame;
    as::hw::HeadState head_state;
    as::hw::LensState lens_state;
    as::hw::GripperState gripper_state;
    as::hw::Odometry odometry;
    for (int i = 0; i < 8; ++i) {
      REQUIRE(robot.left_camera().grab(frame, 10ms) == DeviceStatus::ok);
      const auto at = as::hw::ReadingTime::at(frame.stamp);
      REQUIRE(head.read_state(head_state, at, 10ms) == DeviceStatus::ok);
      REQUIRE(lens.read_state(lens_state, at, 10ms) == DeviceStatus::ok);
      REQUIRE(gripper.read_state(gripper_state, at, 10ms) == DeviceStatus::ok);
      REQUIRE(base.read_odometry(odometry, at, 10ms) == DeviceStatus::ok);
      stamps.push_back(frame.stamp);
      keys["head"].push_back(as::test::key_of(head_state));
      keys["lens"].push_back(as::test::key_of(lens_state));
      keys["gripper"].push_back(as::test::key_of(gripper_state));
      keys["base"].push_back(as::test::key_of(odometry));
    }
  }
};

const RecordedReadings& recorded_readings() {
  static const RecordedReadings readings;
  return readings;
}

// A replay device of the recorded readings, configured. latest() gives the readings in the order
// the run read them, so first the first; a stamp between frames the next frame's reading; the
// run cannot grow, so a stamp after it is not_yet at once. No non-finite reading: the run format
// refuses non-finite numbers when it is read ("corrupted, truncated and missing files" below).
template <typename Interface, typename Replay>
class ReplayFixture final : public as::test::ContractFixture<Interface> {
 public:
  explicit ReplayFixture(const std::string& name) : run_(recorded_readings().folder), device_(run_, name) {
    const RecordedReadings& recorded = recorded_readings();
    const auto& keys = recorded.keys.at(name);
    REQUIRE(device_.configure() == DeviceStatus::ok);
    this->latest = recorded.stamps.front();
    this->latest_key = keys.front();
    this->held = recorded.stamps[2] - 10ms;
    this->held_key = keys[2];
    this->near = 10ms;
    this->too_old = recorded.stamps.front() - run_.reading_tolerance - 1ms;
    this->ahead = recorded.stamps.back() + 1ms;
    this->waits = false;
  }
  Interface& device() override { return device_; }

 private:
  as::replay::RunReader run_;
  Replay device_;
};

}  // namespace

TEST_CASE("replay: the recording devices keep the reading contract and record failed reads at their stamps") {
  using as::sim::SimRobot;
  SECTION("head") {
    check_recording<as::hw::Head, as::replay::RecordingHead>([](SimRobot& r) -> as::hw::Head& { return r.head(); },
                                                             "head", "state");
  }
  SECTION("lens") {
    check_recording<as::hw::Lens, as::replay::RecordingLens>(
        [](SimRobot& r) -> as::hw::Lens& { return r.left_lens(); }, "lens", "state");
  }
  SECTION("gripper") {
    check_recording<as::hw::Gripper, as::replay::RecordingGripper>(
        [](SimRobot& r) -> as::hw::Gripper& { return r.gripper(); }, "gripper", "state");
  }
  SECTION("base") {
    check_recording<as::hw::Base, as::replay::RecordingBase>([](SimRobot& r) -> as::hw::Base& { return r.base(); },
                                                             "base", "odometry");
  }
}

TEST_CASE("replay: the replay devices keep the reading contract, looking readings up by stamp") {
  SECTION("head") {
    ReplayFixture<as::hw::Head, as::replay::ReplayHead> fixture("head");
    as::test::check_reading_contract(fixture);
  }
  SECTION("lens") {
    ReplayFixture<as::hw::Lens, as::replay::ReplayLens> fixture("lens");
    as::test::check_reading_contract(fixture);
  }
  SECTION("gripper") {
    ReplayFixture<as::hw::Gripper, as::replay::ReplayGripper> fixture("gripper");
    as::test::check_reading_contract(fixture);
  }
  SECTION("base") {
    ReplayFixture<as::hw::Base, as::replay::ReplayBase> fixture("base");
    as::test::check_reading_contract(fixture);
  }
}

TEST_CASE("replay: a recorded sim run replays through the tracker and the EKF bit-identically") {
  std::vector<Estimate> live;
  const fs::path& folder = recorded_run(&live);
  REQUIRE(live.size() == 20);
  Scenario scenario;  // only for the same initial regions (deterministic)
  Replay replay(folder);
  CHECK_FALSE(replay.run.incomplete_tail());
  CHECK(replay.run.metadata().configuration.at("purpose") == "test");
  CHECK(replay.run.metadata().heads.at("head").baseline_m == 0.30);
  const auto replayed = track(replay.rig, replay.rig.head(), scenario.left_region, scenario.right_region, 20);
  REQUIRE(replayed.size() == live.size());
  for (std::size_t i = 0; i < live.size(); ++i) CHECK(replayed[i] == live[i]);
  // Every head command of the replay was the recorded one.
  CHECK(replay.run.commands().matched == 20);
  CHECK(replay.run.commands().mismatched == 0);
  CHECK(replay.run.commands().unrecorded == 0);
  // And then the recording ends.
  as::hw::StereoFrame frame;
  CHECK(replay.rig.grab(frame, 10ms) == DeviceStatus::end_of_stream);
  replay.run.verify_frames();
}

TEST_CASE("replay: a whole robot recorded and replayed, its records tallied by device, kind and status") {
  const fs::path folder = fresh_folder("robot");
  std::vector<as::hw::StereoFrame> frames(3);
  std::vector<as::hw::Odometry> odometry(3);
  {
    Scenario scenario;
    Recording recording(folder, scenario.robot);
    auto& robot = recording.robot;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      REQUIRE(robot.rig().grab(frames[i], 100ms) == DeviceStatus::ok);
      REQUIRE(robot.base().read_odometry(odometry[i], as::hw::ReadingTime::at(frames[i].stamp), 10ms) == DeviceStatus::ok);
    }
    as::hw::Odometry stale;
    CHECK(robot.base().read_odometry(stale, as::hw::ReadingTime::at(frames[0].stamp - 1s), 10ms) ==
          DeviceStatus::too_old);
    REQUIRE(robot.base().command_velocity({0.1, 0.0, 0.02}, 10ms) == DeviceStatus::ok);
    as::hw::GripperState gripper;
    REQUIRE(robot.gripper().read_state(gripper, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
    REQUIRE(robot.gripper().close(10ms) == DeviceStatus::ok);
  }
  Replay replay(folder);
  const auto& tallies = replay.run.tallies();
  const auto tally = [&](const char* device, const char* kind) { return tallies.at({device, kind}); };
  CHECK(tally("camera_left", "frame").total() == 3);
  CHECK(tally("camera_right", "frame").count(DeviceStatus::ok) == 3);
  CHECK(tally("camera_left", "frame").first_stamp_ns == frames.front().stamp.ns());
  CHECK(tally("camera_left", "frame").last_stamp_ns == frames.back().stamp.ns());
  CHECK(tally("lens_left", "state").count(DeviceStatus::ok) == 3);
  CHECK(tally("head", "state").count(DeviceStatus::ok) == 3);
  const auto odometry_tally = tally("base", "odometry");
  CHECK(odometry_tally.total() == 4);
  CHECK(odometry_tally.count(DeviceStatus::ok) == 3);
  CHECK(odometry_tally.count(DeviceStatus::too_old) == 1);
  CHECK(tally("base", "velocity").total() == 1);
  CHECK(tally("gripper", "state").total() == 1);
  CHECK(tally("gripper", "close").total() == 1);
  std::size_t total = 0;
  for (const auto& [key, t] : tallies) total += t.total();
  CHECK(total == replay.run.record_count());

  for (std::size_t i = 0; i < frames.size(); ++i) {
    as::hw::StereoFrame frame;
    REQUIRE(replay.rig.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(frame.stamp == frames[i].stamp);
    CHECK(frame.joints.tilt_rad == frames[i].joints.tilt_rad);
    CHECK(frame.left_lens.position == frames[i].left_lens.position);
    as::hw::Odometry read;
    REQUIRE(replay.robot.base().read_odometry(read, as::hw::ReadingTime::at(frame.stamp), 10ms) == DeviceStatus::ok);
    CHECK(read.pose.x_m == odometry[i].pose.x_m);
    CHECK(read.pose.yaw_rad == odometry[i].pose.yaw_rad);
  }
  CHECK(replay.robot.base().command_velocity({0.1, 0.0, 0.02}, 10ms) == DeviceStatus::ok);
  as::hw::GripperState gripper;
  CHECK(replay.robot.gripper().read_state(gripper, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK(replay.robot.gripper().close(10ms) == DeviceStatus::ok);
  CHECK(replay.run.commands().matched == 2);
  CHECK(replay.run.commands().mismatched == 0);
  fs::remove_all(folder);
}

TEST_CASE("replay: readings come back with their original stamps, in order or at a stamp") {
  Replay replay(recorded_run());
  as::hw::Frame a, b;
  REQUIRE(replay.rig.left_camera().grab(a, 10ms) == DeviceStatus::ok);
  REQUIRE(replay.rig.left_camera().grab(b, 10ms) == DeviceStatus::ok);
  CHECK((b.stamp - a.stamp) == 40ms);
  CHECK(b.sequence == a.sequence + 1);
  as::hw::LensState lens;
  // latest(): the lens' readings in the order the run read them.
  REQUIRE(replay.rig.left_lens().read_state(lens, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK(lens.position == 500.0);
  CHECK(lens.stamp == a.stamp);
  // At a stamp, whatever was read before: the reading recorded at that frame.
  REQUIRE(replay.rig.left_lens().read_state(lens, as::hw::ReadingTime::at(b.stamp), 10ms) == DeviceStatus::ok);
  CHECK(lens.stamp == b.stamp);
  REQUIRE(replay.rig.left_lens().read_state(lens, as::hw::ReadingTime::at(a.stamp), 10ms) == DeviceStatus::ok);
  CHECK(lens.stamp == a.stamp);
  // A different command than recorded is counted, with where it differs.
  replay.rig.head().command({0.0, 0.0, 0.0}, {}, 10ms);
  CHECK(replay.run.commands().mismatched == 1);
  CHECK_THAT(replay.run.commands().first_mismatch, Catch::Contains("run.log:"));
}

TEST_CASE("replay: a half-written run is readable up to its last complete record") {
  const fs::path folder = fresh_folder("half");
  copy_run(recorded_run(), folder);
  auto lines = lines_of(folder / "run.log");
  const std::size_t keep = lines.size() / 2;
  lines.resize(keep);
  lines.back() = lines.back().substr(0, lines.back().size() / 2);  // cut in the middle of a record
  write_lines(folder / "run.log", lines, false);
  as::replay::RunReader run(folder);
  CHECK(run.incomplete_tail());
  CHECK(run.record_count() == keep - 2);  // minus the header and the cut line
  fs::remove_all(folder);
}

TEST_CASE("replay: corrupted, truncated and missing files are rejected with file, line and reason") {
  const fs::path folder = fresh_folder("bad");
  const auto expect_error = [&](const std::string& line_text, std::size_t line, const std::string& reason) {
    copy_run(recorded_run(), folder);
    auto lines = lines_of(folder / "run.log");
    lines[line - 1] = line_text;
    write_lines(folder / "run.log", lines);
    try {
      as::replay::RunReader run(folder);
      FAIL("no error for '" << line_text << "'");
    } catch (const as::core::ParseError& e) {
      CHECK(e.line() == line);
      CHECK_THAT(e.file(), Catch::EndsWith("run.log"));
      CHECK_THAT(e.reason(), Catch::Contains(reason));
    }
  };
  expect_error("# something else", 1, "header");
  expect_error("12x camera_left frame ok 1 frames/a.png", 3, "stamp");
  expect_error("0 camera_left frame ok", 3, "fields");
  expect_error("0 head state sideways 1 2 3 0", 3, "unknown status");
  expect_error("0 head state ok 0.1 abc 0.3 0", 4, "not a finite number");
  expect_error("0 head command ok 0.1 nan 0.3 0 0", 4, "not a finite number");
  expect_error("0 head teleport ok", 4, "unknown record kind");
  expect_error("0 camera_left frame ok 7 frames/none.png", 3, "missing");

  // A frame file that is truncated: found by verify_frames() and by the camera.
  copy_run(recorded_run(), folder);
  fs::path first_frame;
  for (const auto& entry : fs::directory_iterator(folder / "frames")) {
    if (first_frame.empty() || entry.path() < first_frame) first_frame = entry.path();
  }
  fs::resize_file(first_frame, 40);
  {
    as::replay::RunReader run(folder);
    CHECK_THROWS_AS(run.verify_frames(), as::core::ParseError);
    as::replay::ReplayCamera camera(run, first_frame.filename().string().rfind("camera_left", 0) == 0 ? "camera_left"
                                                                                                     : "camera_right");
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    as::hw::Frame frame;
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::invalid_reading);
    CHECK_THAT(camera.last_error(), Catch::Contains("cannot be decoded"));
  }
  // A missing or malformed metadata file.
  fs::remove(folder / "metadata.yml");
  CHECK_THROWS_WITH(as::replay::RunReader(folder), Catch::Contains("metadata.yml") && Catch::Contains("missing"));
  std::ofstream(folder / "metadata.yml") << "%YAML:1.0\nformat: something\n";
  CHECK_THROWS_WITH(as::replay::RunReader(folder), Catch::Contains("not an activesense-run"));
  std::ofstream(folder / "metadata.yml", std::ios::trunc) << "{{{ not yaml";
  CHECK_THROWS_AS(as::replay::RunReader(folder), as::core::ParseError);
  // A missing log.
  fs::remove_all(folder);
  CHECK_THROWS_AS(as::replay::RunReader(folder), as::core::ParseError);
}

TEST_CASE("replay: the recorder refuses a folder that holds something") {
  const fs::path folder = fresh_folder("occupied");
  fs::create_directories(folder);
  std::ofstream(folder / "x.txt") << "x";
  CHECK_THROWS_WITH(as::replay::RunWriter(folder), Catch::Contains("not empty"));
  fs::remove_all(folder);
}

namespace test_replay_hostile {

// The recorded run with `line` inserted after the header, read; the ParseError's reason, or ""
// when it reads.
std::string read_with(const fs::path& folder, const std::string& line) {
  copy_run(recorded_run(), folder);
  auto lines = lines_of(folder / "run.log");
  lines.insert(lines.begin() + 1, line);
  write_lines(folder / "run.log", lines);
  try {
    as::replay::RunReader run(folder);
    return "";
  } catch (const as::core::ParseError& e) {
    CHECK(e.line() == 2);
    return e.reason();
  }
}

// The recorded run with `from` replaced by `to` in metadata.yml, read; the ParseError's message.
std::string metadata_with(const fs::path& folder, const std::string& from, const std::string& to) {
  copy_run(recorded_run(), folder);
  std::ifstream in(folder / "metadata.yml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  std::ofstream(folder / "metadata.yml", std::ios::trunc) << s;
  try {
    as::replay::RunReader run(folder);
    return "";
  } catch (const as::core::ParseError& e) {
    CHECK_THAT(e.file(), Catch::EndsWith("metadata.yml"));
    return e.what();
  }
}

}  // namespace test_replay_hostile

TEST_CASE("replay: a failed call's record carries no fields and is replayed as that failure") {
  const fs::path folder = fresh_folder("failed_records");
  copy_run(recorded_run(), folder);
  auto lines = lines_of(folder / "run.log");
  lines.insert(lines.begin() + 1, {"0 camera_left frame timeout", "0 base odometry fault", "0 lens_left state fault"});
  write_lines(folder / "run.log", lines);
  as::replay::RunReader run(folder);
  as::replay::ReplayCamera camera(run, "camera_left");
  as::replay::ReplayBase base(run, "base");
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  REQUIRE(as::hw::bring_up(base) == DeviceStatus::ok);
  as::hw::Frame frame;
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::timeout);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::ok);  // the next, recorded frame
  CHECK(frame.sequence == 60);
  as::hw::Odometry odometry;
  CHECK(base.read_odometry(odometry, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::fault);
  fs::remove_all(folder);
}

TEST_CASE("replay: hostile records are refused while reading so that replaying cannot throw") {
  using test_replay_hostile::read_with;
  const fs::path folder = fresh_folder("hostile");
  CHECK(read_with(folder, "0 camera_left frame ok 60 frames/camera_left_00000060.png").empty());
  const std::vector<std::pair<std::string, std::string>> refused{
      {"0 camera_left frame ok -1 frames/camera_left_00000060.png", "not an unsigned integer"},
      {"0 camera_left frame ok 1e3 frames/camera_left_00000060.png", "not an unsigned integer"},
      {"0 camera_left frame ok 99999999999999999999 frames/camera_left_00000060.png", "not an unsigned integer"},
      // Frame paths outside the run folder, or too long for the file system.
      {"0 camera_left frame ok 1 /etc/hostname", "inside the run folder"},
      {"0 camera_left frame ok 1 ../../../../etc/passwd", "inside the run folder"},
      {"0 camera_left frame ok 1 frames/../../x.png", "inside the run folder"},
      {"0 camera_left frame ok 1 frames/" + std::string(300, 'a') + ".png", "inside the run folder"},
      {"0 camera_left frame ok 1 frames", "inside the run folder"},
      // A lens state the replay lens would convert to a size or a negative focal length.
      {"0 lens_left state ok 500 1581 1581 319.5 239.5 1e10 480 0", "image width and height"},
      {"0 lens_left state ok 500 1581 1581 319.5 239.5 0 480 0", "image width and height"},
      {"0 lens_left state ok 500 -1581 1581 319.5 239.5 640 480 0", "focal lengths"},
      // The gripper's fifth field: a number or "nan", checked while reading.
      {"0 gripper state ok 1 0 0 0 wide", "field 5"},
      // A failed record with fields must still have its kind's shape.
      {"0 lens_left command fault abc", "not a finite number"},
  };
  for (const auto& [line, reason] : refused) CHECK_THAT(read_with(folder, line), Catch::Contains(reason));
  CHECK(read_with(folder, "0 gripper state ok 1 0 0 0 nan").empty());
  // A device that reported nonsense (a NaN angle, an infinite odometry) is kept as it gave it;
  // the replay gives it as an invalid reading (docs/reliability.md, the fault matrix).
  CHECK(read_with(folder, "0 head state ok 0.1 nan 0.3 0").empty());
  CHECK(read_with(folder, "0 base odometry ok 0 0 inf 0 0 0 0").empty());
  CHECK(read_with(folder, "0 lens_left state ok 500 nan 1581 319.5 239.5 640 480 0").empty());
  fs::remove_all(folder);
}

TEST_CASE("replay: a head geometry ReplayHead could not build is a ParseError of metadata.yml") {
  using test_replay_hostile::metadata_with;
  const fs::path folder = fresh_folder("hostile_metadata");
  CHECK_THAT(metadata_with(folder, "tilt_min_rad: -1.0471975511965976", "tilt_min_rad: 2.0"),
             Catch::Contains("heads[0].head geometry"));
  CHECK_THAT(metadata_with(folder, "tilt_min_rad: -1.0471975511965976", "tilt_min_rad: .nan"),
             Catch::Contains("'heads[0].tilt_min_rad' must be a finite number"));
  CHECK_THAT(metadata_with(folder, "baseline_m: 0.29999999999999999", "baseline_m: .inf"),
             Catch::Contains("'heads[0].baseline_m' must be a finite number"));
  CHECK_THAT(metadata_with(folder, "data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,",
                           "data: [5, 0, 0, 0, 0, 5, 0, 0, 0, 0, 5, 0,"),
             Catch::Contains("'heads[0].mount_left' must be a rigid transform"));
  CHECK_THAT(metadata_with(folder, "rows: 11", "rows: 100000"), Catch::Contains("declares 600000 elements"));
  CHECK_THAT(metadata_with(folder, "width: 640", "width: 1e20"), Catch::Contains("'lenses[0].width'"));
  fs::remove_all(folder);
}
