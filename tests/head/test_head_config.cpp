// The head configuration file, the head it builds, and the bring-up sweep, over pseudo-terminals
// served by the fake PTU and Dynamixel bus.
#include "activesense/head/head_config.hpp"
#include "activesense/head/limit_sweep.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

#include "support/fake_dynamixel.hpp"
#include "support/fake_ptu.hpp"
#include "support/pseudo_terminal.hpp"

namespace head = activesense::head;
using activesense::core::ParseError;
using activesense::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

const std::string example = std::string(ACTIVESENSE_SOURCE_DIR) + "/examples/config/head.yml";

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The example file with one line replaced (by regex), written to a temporary file.
// One file per process: ctest runs the test cases of this file in parallel processes.
std::string variant(const std::string& pattern, const std::string& replacement) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("activesense_head_variant_" + std::to_string(::getpid()) + ".yml")).string();
  std::ofstream(file) << std::regex_replace(read_text(example), std::regex(pattern), replacement);
  return file;
}

}  // namespace

TEST_CASE("The example head configuration loads with its units converted", "[head]") {
  const head::HeadConfig config = head::load_head_config(example);
  CHECK(config.baseline_m == 0.30);
  CHECK(config.limits.tilt_min_rad == Approx(-45 * M_PI / 180));
  CHECK(config.limits.vergence_max_rad == Approx(30 * M_PI / 180));
  REQUIRE(config.ptu);
  CHECK(config.ptu->port.path == "/dev/ttyUSB0");
  CHECK(config.ptu->port.baud_rate == 9600);
  CHECK(config.ptu->reply_timeout == 500ms);
  REQUIRE(config.dynamixel);
  CHECK(config.dynamixel->port.baud_rate == 1000000);
  CHECK(config.tilt.device == head::JointDevice::ptu);
  CHECK(config.tilt.ptu_axis == activesense::ptu::PtuAxis::tilt);
  CHECK(config.vergence_left.device == head::JointDevice::dynamixel);
  CHECK(config.vergence_left.servo_id == 1);
  CHECK(config.vergence_right.servo_id == 2);
  CHECK(config.vergence_right.mapping.sign == -1.0);
}

TEST_CASE("A head configuration that OpenCV wrote, with its %YAML:1.0 directive, still loads", "[head]") {
  const head::HeadConfig config = head::load_head_config(variant("^# A head", "%YAML:1.0\n---\n# A head"));
  CHECK(config.baseline_m == 0.30);
  CHECK(config.vergence_right.servo_id == 2);
}

TEST_CASE("Head configurations with mistakes are refused with the key named", "[head]") {
  CHECK_THROWS_WITH(head::load_head_config("/no/such/head.yml"), Catch::Contains("cannot be opened"));
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases{
      {{"format: activesense-head", "format: other"}, "not an activesense-head file"},
      {{"baseline_m: 0.30\n", ""}, "'baseline_m' is missing"},
      {{"baseline_m: 0.30", "baseline_m: -1"}, "baseline_m"},
      {{"baseline_m: 0.30", "baseline_m: wide"}, "'baseline_m' must be a number"},
      {{"tilt_max_deg: 30", "tilt_max_deg: -50"}, "tilt_min_rad"},
      {{"baud_rate: 9600", "baud_rate: 9601"}, "'ptu.baud_rate' 9601 is not a supported baud rate"},
      {{"device: ptu, axis: tilt", "device: ptu, axis: roll"}, "must be tilt or pan"},
      {{"device: ptu, axis: tilt", "device: camera, axis: tilt"}, "must be ptu or dynamixel"},
      {{"id: 2, sign: -1", "id: 300, sign: -1"}, "'vergence_right.id' must be a finite number in [0, 252], got 300"},
      {{"id: 2, sign: -1", "id: 2, sign: 2"}, "'vergence_right.sign' must be 1 or -1"},
      {{"id: 2, sign: -1", "id: 1, sign: -1"}, "'vergence_right' uses an axis or servo another joint uses"},
      {{"ptu: \\{[^\\n]*\\n", ""}, "'tilt' is on the ptu, but there is no 'ptu' section"},
      {{"vergence_left: \\{[^\\n]*\\n", ""}, "'vergence_left' is missing"},
      {{"port: \"/dev/ttyUSB1\", ", ""}, "'dynamixel.port' is missing"},
      {{"reply_timeout_ms: 500", "reply_timeout_ms: 0"}, "'ptu.reply_timeout_ms' must be a finite number in [1, 600000], got 0"},
      {{"format_version: 1", "format_version: 2"}, "format_version must be 1"},
      {{"format: activesense-head\n", "[[[ : :\nformat: activesense-head\n"}, ":6: malformed"},
      {{"^# A head", "%YAML:1.0\n---\n[[[ : :\n# A head"}, ":8: malformed"},
      // Hostile values (issue #24): each refused by name before a conversion or a later failure.
      {{"baud_rate: 9600", "baud_rate: 1e20"}, "'ptu.baud_rate' must be a finite number in [1, 100000000], got 1e+20"},
      {{"baud_rate: 9600", "baud_rate: 9600.5"}, "'ptu.baud_rate' must be an integer"},
      {{"reply_timeout_ms: 500", "reply_timeout_ms: 0.4"}, "'ptu.reply_timeout_ms' must be a finite number in [1, 600000]"},
      {{"reply_timeout_ms: 500", "reply_timeout_ms: 2.5"}, "'ptu.reply_timeout_ms' must be an integer"},
      {{"tilt_max_deg: 30", "tilt_max_deg: 1e308"}, "'tilt_max_deg' must be a finite number in [-360, 360]"},
      {{"tilt_max_deg: 30", "tilt_max_deg: .nan"}, "'tilt_max_deg' must be a finite number"},
      {{"sign: -1, offset_deg: 0", "sign: -1, offset_deg: 1e300"}, "'vergence_right.offset_deg' must be a finite number in [-360, 360]"},
      {{"port: \"/dev/ttyUSB0\"", "port: \"\""}, "'ptu.port' must not be empty"},
  };
  for (const auto& [edit, message] : cases) {
    INFO(edit.first << " -> " << edit.second);
    const std::string file = variant(edit.first, edit.second);
    CHECK_THROWS_AS(head::load_head_config(file), ParseError);
    CHECK_THROWS_WITH(head::load_head_config(file), Catch::Contains(message));
  }
}

TEST_CASE("A configured head on pseudo-terminals sweeps its limits", "[head]") {
  activesense::test::FakePtu ptu_device;
  activesense::test::FakeDynamixelBus servo_bus({1, 2});
  activesense::test::PseudoTerminal ptu_line([&](const std::vector<std::uint8_t>& in) { return ptu_device(in); });
  activesense::test::PseudoTerminal servo_line([&](const std::vector<std::uint8_t>& in) { return servo_bus(in); });
  const std::string file = variant("/dev/ttyUSB0", ptu_line.path());
  const std::string with_ptu = read_text(file);
  std::ofstream(file) << std::regex_replace(with_ptu, std::regex("/dev/ttyUSB1"), servo_line.path());

  head::ConfiguredHead configured(head::load_head_config(file));
  REQUIRE(activesense::hw::bring_up(configured.head()) == DeviceStatus::ok);
  head::SweepSettings settings;
  settings.fraction = 0.2;
  settings.speeds = {1.2, 3.0};
  std::vector<head::SweepStop> stops;
  const DeviceStatus status =
      head::sweep_limits(configured.head(), settings, [&](const head::SweepStop& stop) { stops.push_back(stop); });
  INFO(configured.last_error());
  REQUIRE(status == DeviceStatus::ok);
  REQUIRE(stops.size() == 8);
  const double tilt_step = 46.2857 * M_PI / 648000, servo_step = 2 * M_PI / 4096;
  // The PTU joint reports "settled" within one step of the goal's step (PtuJoint's settled_steps),
  // and the goal is rounded to the nearest step: 1.5 steps at most (one step was exceeded by
  // 0.02 % when the motion was read one step short of its end).
  const double tilt_bound = 1.5 * tilt_step;
  for (const auto& stop : stops) {
    INFO(stop.joint);
    CHECK(std::fabs(stop.reached.tilt_rad - stop.goal.tilt_rad) <= tilt_bound);
    CHECK(std::fabs(stop.reached.vergence_left_rad - stop.goal.vergence_left_rad) <= servo_step);
    CHECK(std::fabs(stop.reached.vergence_right_rad - stop.goal.vergence_right_rad) <= servo_step);
  }
  CHECK(stops[1].joint == "tilt");
  CHECK(stops[1].goal.tilt_rad == Approx(0.2 * -45 * M_PI / 180));
  CHECK(stops[6].goal.vergence_right_rad == Approx(0.2 * 30 * M_PI / 180));
  // The mirrored right servo went below its centre for a positive head angle.
  settings.fraction = 1.5;
  CHECK(head::sweep_limits(configured.head(), settings, [](const head::SweepStop&) {}) ==
        DeviceStatus::invalid_argument);
}

TEST_CASE("A configured head whose serial devices send garbage or are unplugged mid-run fails its calls with "
          "the reason, promptly", "[head]") {
  // The fault matrix's serial rows (docs/reliability.md): the PTU answers noise for a while,
  // then sanely again; then the servos' adapter is pulled out.
  activesense::test::FakePtu ptu_device;
  activesense::test::FakeDynamixelBus servo_bus({1, 2});
  std::atomic<bool> garbage{false};
  activesense::test::PseudoTerminal ptu_line([&](const std::vector<std::uint8_t>& in) {
    return garbage ? activesense::test::FakePtu::noise_reply() : ptu_device(in);
  });
  activesense::test::PseudoTerminal servo_line([&](const std::vector<std::uint8_t>& in) { return servo_bus(in); });
  const std::string file = variant("/dev/ttyUSB0", ptu_line.path());
  const std::string with_ptu = read_text(file);
  std::ofstream(file) << std::regex_replace(with_ptu, std::regex("/dev/ttyUSB1"), servo_line.path());
  head::ConfiguredHead configured(head::load_head_config(file));
  activesense::hw::Head& head = configured.head();
  REQUIRE(activesense::hw::bring_up(head) == DeviceStatus::ok);
  const auto read = [&] {
    activesense::hw::HeadState state;
    const auto start = std::chrono::steady_clock::now();
    const DeviceStatus status = head.read_state(state, activesense::hw::ReadingTime::latest(), 2s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds < 2.5);  // within the call's timeout (the PTU's reply timeout is 0.5 s), never hanging
    if (status == DeviceStatus::ok) CHECK(state.joints.all_finite());
    return status;
  };
  REQUIRE(read() == DeviceStatus::ok);

  garbage = true;
  const DeviceStatus noisy = read();
  INFO(configured.last_error());
  CHECK(noisy == DeviceStatus::invalid_reading);
  CHECK(head.command({0.1, 0.0, 0.0}, {}, 2s) == DeviceStatus::invalid_reading);
  garbage = false;
  // The PTU answers sanely again: the head reads again (within a few calls, the noise drained).
  bool recovered = false;
  for (int attempt = 0; attempt < 5 && !recovered; ++attempt) recovered = read() == DeviceStatus::ok;
  CHECK(recovered);

  servo_line.hang_up();
  const DeviceStatus unplugged = read();
  CHECK(unplugged == DeviceStatus::fault);
  CHECK_THAT(configured.last_error(), Catch::Contains("dynamixel") || Catch::Contains(servo_line.path()));
  CHECK(read() == DeviceStatus::fault);  // and stays failed, promptly
  CHECK(head.command({0.0, 0.05, -0.05}, {}, 2s) == DeviceStatus::fault);
}

TEST_CASE("A configured head whose ports do not exist fails at configure with the reason", "[head]") {
  head::ConfiguredHead configured(head::load_head_config(example));
  if (std::filesystem::exists("/dev/ttyUSB0")) return;  // a real device here: do not touch it
  CHECK(configured.head().configure() == DeviceStatus::fault);
  CHECK(configured.last_error().find("/dev/ttyUSB0") != std::string::npos);
}
