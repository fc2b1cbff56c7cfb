// The device interfaces: lifecycle, statuses reaching the caller, the stereo rig's
// synchronisation, its readings at the frame's stamp, its deadline and its rejection of
// non-finite readings, with scripted fake devices.
#include <catch2/catch.hpp>

#include <deque>
#include <limits>
#include <optional>
#include <thread>

#include "activesense/hw.hpp"

namespace as = activesense;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

// A camera that plays a script of (status, stamp) pairs.
class ScriptedCamera final : public as::hw::Camera {
 public:
  std::deque<std::pair<DeviceStatus, std::int64_t>> script;
  int grabs = 0;
  DeviceStatus grab(as::hw::Frame& frame, std::chrono::nanoseconds) override {
    if (!active()) return DeviceStatus::not_active;
    ++grabs;
    if (script.empty()) return DeviceStatus::end_of_stream;
    const auto [status, stamp] = script.front();
    script.pop_front();
    if (status != DeviceStatus::ok) return status;
    frame.image = cv::Mat(8, 8, CV_8U, cv::Scalar(stamp % 256));
    frame.stamp = as::core::Stamp(stamp);
    frame.sequence = std::uint64_t(grabs);
    return DeviceStatus::ok;
  }
};

// A camera stuck on one stamp: delivers it at once, whatever the timeout, like a driver with
// a full queue of stale frames. After two seconds it faults, so that a rig that ignored its
// own deadline ends (and fails the test) instead of hanging it.
class StaleCamera final : public as::hw::Camera {
 public:
  DeviceStatus grab(as::hw::Frame& frame, std::chrono::nanoseconds) override {
    if (!active()) return DeviceStatus::not_active;
    const auto now = std::chrono::steady_clock::now();
    if (grabs++ == 0) first_ = now;
    if (now - first_ > std::chrono::seconds(2)) return DeviceStatus::fault;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    frame.image = cv::Mat(8, 8, CV_8U, cv::Scalar(0));
    frame.stamp = as::core::Stamp(0);
    frame.sequence = std::uint64_t(grabs);
    return DeviceStatus::ok;
  }
  int grabs = 0;

 private:
  std::chrono::steady_clock::time_point first_;
};

// The reading time each read was asked at, and a status to answer with; too_old for a stamp
// before `kept_from` (the device's history).
struct ScriptedReading {
  std::optional<as::hw::ReadingTime> asked;
  DeviceStatus read_status = DeviceStatus::ok;
  std::optional<as::core::Stamp> kept_from;
  DeviceStatus read(as::hw::ReadingTime when) {
    asked = when;
    if (kept_from && when.stamp() && *when.stamp() < *kept_from) return DeviceStatus::too_old;
    return read_status;
  }
};

class FakeLens final : public as::hw::Lens, public ScriptedReading {
 public:
  as::geometry::ZoomLensModel<double> model =
      as::geometry::ZoomLensModel<double>::parametric({500, 500, 319.5, 239.5, 640, 480}, 10.0);
  double commanded = -1.0;
  double reported_fx = 500.0;
  const as::geometry::ZoomLensModel<double>& calibration() const override { return model; }
  DeviceStatus command_position(double position, std::chrono::nanoseconds) override {
    if (!active()) return DeviceStatus::not_active;
    if (!position_in_range(position)) return DeviceStatus::invalid_argument;
    commanded = position;
    return DeviceStatus::ok;
  }
  DeviceStatus read_state(as::hw::LensState& state, as::hw::ReadingTime when, std::chrono::nanoseconds) override {
    if (!active()) return DeviceStatus::not_active;
    if (const DeviceStatus status = read(when); status != DeviceStatus::ok) return status;
    state.intrinsics = model.intrinsics(0.0);
    state.intrinsics.fx = reported_fx;
    return DeviceStatus::ok;
  }
};

class FakeHead final : public as::hw::Head, public ScriptedReading {
 public:
  as::geometry::StereoHead<double> model{0.3};
  double tilt = 0.1;
  const as::geometry::StereoHead<double>& geometry() const override { return model; }
  DeviceStatus command(const as::geometry::HeadJointState<double>& goal, const as::hw::HeadSpeeds&,
                       std::chrono::nanoseconds) override {
    return goal_allowed(goal) ? DeviceStatus::ok : DeviceStatus::invalid_argument;
  }
  DeviceStatus read_state(as::hw::HeadState& state, as::hw::ReadingTime when, std::chrono::nanoseconds) override {
    if (const DeviceStatus status = read(when); status != DeviceStatus::ok) return status;
    state.joints.tilt_rad = tilt;
    return DeviceStatus::ok;
  }
};

struct Rig {
  ScriptedCamera left, right;
  FakeLens left_lens, right_lens;
  FakeHead head;
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 5ms};
  Rig() {
    for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&left, &right, &left_lens, &right_lens, &head}) {
      REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
    }
  }
};

}  // namespace

TEST_CASE("hw: the lifecycle gates every call") {
  ScriptedCamera camera;
  camera.script = {{DeviceStatus::ok, 1}};
  as::hw::Frame frame;
  CHECK(camera.lifecycle_state() == as::hw::LifecycleState::unconfigured);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::not_active);
  CHECK(camera.activate() == DeviceStatus::not_active);  // not configured
  CHECK(camera.configure() == DeviceStatus::ok);
  CHECK(camera.activate() == DeviceStatus::ok);
  CHECK(camera.configure() == DeviceStatus::not_active);  // cannot re-configure while active
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::ok);
  CHECK(camera.deactivate() == DeviceStatus::ok);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::not_active);
  CHECK(camera.lifecycle_state() == as::hw::LifecycleState::inactive);
}

TEST_CASE("hw: the stereo rig pairs frames by stamp and drops the lagging camera's old frame") {
  Rig r;
  r.left.script = {{DeviceStatus::ok, 0}, {DeviceStatus::ok, 40'000'000}};
  r.right.script = {{DeviceStatus::ok, 41'000'000}};
  as::hw::StereoFrame frame;
  REQUIRE(r.rig.grab(frame, 100ms) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 40'000'000);
  CHECK(r.left.grabs == 2);
  CHECK(frame.joints.tilt_rad == 0.1);
  CHECK(frame.left_lens.intrinsics.fx == 500.0);
  // The head and both lenses are read at the left frame's stamp.
  const auto capture = as::hw::ReadingTime::at(as::core::Stamp(40'000'000));
  CHECK(r.head.asked == capture);
  CHECK(r.left_lens.asked == capture);
  CHECK(r.right_lens.asked == capture);
}

TEST_CASE("hw: a reading the devices cannot give at the frame's stamp reaches the caller as it is") {
  for (const DeviceStatus status : {DeviceStatus::not_yet, DeviceStatus::fault}) {
    INFO(as::hw::to_string(status));
    Rig r;
    ScriptedReading* devices[] = {&r.head, &r.left_lens, &r.right_lens};
    for (ScriptedReading* failing : devices) {
      for (ScriptedReading* device : devices) device->read_status = device == failing ? status : DeviceStatus::ok;
      r.left.script = {{DeviceStatus::ok, 0}};
      r.right.script = {{DeviceStatus::ok, 0}};
      as::hw::StereoFrame frame;
      frame.stamp = as::core::Stamp(7);
      CHECK(r.rig.grab(frame, 10ms) == status);
      CHECK(frame.stamp.ns() == 7);
      CHECK(frame.left.empty());
    }
  }
  CHECK(std::string(as::hw::to_string(DeviceStatus::too_old)) == "too_old");
  CHECK(std::string(as::hw::to_string(DeviceStatus::not_yet)) == "not_yet");
}

TEST_CASE("hw: a pair older than a device's readings is dropped for the next one, too_old at the timeout") {
  for (const int failing : {0, 1, 2}) {
    INFO("device " << failing);
    Rig r;
    ScriptedReading* reading[] = {&r.head, &r.left_lens, &r.right_lens};
    // The joint states began at 40 ms: the frames queued before them cannot be used.
    reading[failing]->kept_from = as::core::Stamp(40'000'000);
    r.left.script = {{DeviceStatus::ok, 0}, {DeviceStatus::ok, 20'000'000}, {DeviceStatus::ok, 40'000'000}};
    r.right.script = {{DeviceStatus::ok, 0}, {DeviceStatus::ok, 20'000'000}, {DeviceStatus::ok, 40'000'000}};
    as::hw::StereoFrame frame;
    REQUIRE(r.rig.grab(frame, 100ms) == DeviceStatus::ok);
    CHECK(frame.stamp.ns() == 40'000'000);
    CHECK(r.left.grabs == 3);
    CHECK(r.right.grabs == 3);
  }
  // A stale pair, then the camera times out: too_old (why there is no frame), not timeout.
  {
    Rig r;
    r.head.kept_from = as::core::Stamp(40'000'000);
    r.left.script = {{DeviceStatus::ok, 0}, {DeviceStatus::timeout, 0}};
    r.right.script = {{DeviceStatus::ok, 0}, {DeviceStatus::ok, 40'000'000}};
    as::hw::StereoFrame frame;
    CHECK(r.rig.grab(frame, 100ms) == DeviceStatus::too_old);
    CHECK(frame.left.empty());
  }
  // Every pair too old (a camera stuck on a stale frame): too_old once the timeout has passed,
  // the frame left as it was.
  ScriptedCamera right;
  StaleCamera left;
  FakeLens left_lens, right_lens;
  FakeHead head;
  for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&left, &right, &left_lens, &right_lens, &head}) {
    REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
  }
  for (int i = 0; i < 100000; ++i) right.script.push_back({DeviceStatus::ok, 0});
  head.kept_from = as::core::Stamp(1);
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 5ms};
  as::hw::StereoFrame frame;
  frame.stamp = as::core::Stamp(7);
  const auto start = std::chrono::steady_clock::now();
  CHECK(rig.grab(frame, 50ms) == DeviceStatus::too_old);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));  // the deadline, not the stale camera's fault at 2 s
  CHECK(left.grabs > 1);
  CHECK(frame.stamp.ns() == 7);
  CHECK(frame.left.empty());
}

TEST_CASE("hw: a pair not after the last one delivered is dropped, a clock that jumped back ends in too_old") {
  Rig r;
  // A driver that repeats a frame, then delivers one out of order: both dropped for the next.
  r.left.script = {{DeviceStatus::ok, 40'000'000}, {DeviceStatus::ok, 40'000'000}, {DeviceStatus::ok, 20'000'000},
                   {DeviceStatus::ok, 60'000'000}};
  r.right.script = r.left.script;
  as::hw::StereoFrame frame;
  REQUIRE(r.rig.grab(frame, 100ms) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 40'000'000);
  REQUIRE(r.rig.grab(frame, 100ms) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 60'000'000);
  CHECK(r.left.grabs == 4);
  CHECK(r.rig.dropped_out_of_order() == 2);
  // The clock jumped back an hour: every later pair is older than the last one delivered; the
  // caller gets too_old at the deadline, the frame as it was (the task fails on it).
  for (int i = 0; i < 100000; ++i) {
    r.left.script.push_back({DeviceStatus::ok, 1'000'000 + i});
    r.right.script.push_back({DeviceStatus::ok, 1'000'000 + i});
  }
  const auto start = std::chrono::steady_clock::now();
  CHECK(r.rig.grab(frame, 30ms) == DeviceStatus::too_old);
  CHECK(std::chrono::steady_clock::now() - start < 1s);
  CHECK(frame.stamp.ns() == 60'000'000);
}

TEST_CASE("hw: a camera's timeout or fault reaches the caller and leaves the frame as it was") {
  Rig r;
  as::hw::StereoFrame frame;
  frame.stamp = as::core::Stamp(7);
  r.left.script = {{DeviceStatus::timeout, 0}};
  CHECK(r.rig.grab(frame, 10ms) == DeviceStatus::timeout);
  r.left.script = {{DeviceStatus::ok, 0}};
  r.right.script = {{DeviceStatus::fault, 0}};
  CHECK(r.rig.grab(frame, 10ms) == DeviceStatus::fault);
  r.left.script = {{DeviceStatus::ok, 0}};
  r.right.script = {{DeviceStatus::ok, 0}};
  r.head.read_status = DeviceStatus::timeout;
  CHECK(r.rig.grab(frame, 10ms) == DeviceStatus::timeout);
  CHECK(frame.stamp.ns() == 7);
  CHECK(frame.left.empty());
}

TEST_CASE("hw: non-finite readings are rejected, not passed on") {
  Rig r;
  as::hw::StereoFrame frame;
  r.left.script = {{DeviceStatus::ok, 0}};
  r.right.script = {{DeviceStatus::ok, 0}};
  r.head.tilt = std::numeric_limits<double>::quiet_NaN();
  CHECK(r.rig.grab(frame, 10ms) == DeviceStatus::invalid_reading);
  r.head.tilt = 0.0;
  r.left.script = {{DeviceStatus::ok, 0}};
  r.right.script = {{DeviceStatus::ok, 0}};
  r.right_lens.reported_fx = std::numeric_limits<double>::infinity();
  CHECK(r.rig.grab(frame, 10ms) == DeviceStatus::invalid_reading);
  CHECK(frame.left.empty());
}

TEST_CASE("hw: a camera that keeps delivering stale frames ends in a timeout within about the timeout") {
  StaleCamera left;
  ScriptedCamera right;
  FakeLens left_lens, right_lens;
  FakeHead head;
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 5ms};
  for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&left, &right, &left_lens, &right_lens, &head}) {
    REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
  }
  right.script = {{DeviceStatus::ok, 1'000'000'000}};
  as::hw::StereoFrame frame;
  const auto start = std::chrono::steady_clock::now();
  CHECK(rig.grab(frame, 50ms) == DeviceStatus::timeout);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CHECK(elapsed >= 50ms);
  CHECK(elapsed < 150ms);
  CHECK(left.grabs > 1);  // it was grabbed again, and again, until the deadline
  CHECK_FALSE(head.asked.has_value());
  CHECK(frame.left.empty());
}

TEST_CASE("hw: commands outside the limits or non-finite are refused before they are sent") {
  Rig r;
  CHECK(r.left_lens.command_focal_length(1000.0, 10ms) == DeviceStatus::ok);
  CHECK(r.left_lens.commanded == Approx(r.left_lens.model.focal_to_position(1000.0)));
  CHECK(r.left_lens.command_focal_length(100.0, 10ms) == DeviceStatus::invalid_argument);
  CHECK(r.left_lens.command_focal_length(std::numeric_limits<double>::quiet_NaN(), 10ms) ==
        DeviceStatus::invalid_argument);
  CHECK(r.left_lens.command_position(1e6, 10ms) == DeviceStatus::invalid_argument);
  CHECK(r.head.command({2.0, 0.0, 0.0}, {}, 10ms) == DeviceStatus::invalid_argument);
  CHECK(r.head.command({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}, {}, 10ms) ==
        DeviceStatus::invalid_argument);
  CHECK(r.head.command({0.1, -0.1, 0.1}, {}, 10ms) == DeviceStatus::ok);
  CHECK(std::string(as::hw::to_string(DeviceStatus::invalid_reading)) == "invalid_reading");
}
