// The device fault matrix (docs/reliability.md): the gripping task on the simulated robot, every
// device recorded, with one device failing mid-run. For each fault: the run's status, the base
// stopped, and the recording intact up to the fault (read back, the failure replayed as such).
#include <functional>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <limits>
#include <optional>
#include <utility>

#include <opencv2/core.hpp>

#include <unistd.h>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/head/head_config.hpp"
#include "activesense/replay/player.hpp"
#include "activesense/replay/recorder.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/task/gripping_task.hpp"
#include "support/fake_dynamixel.hpp"
#include "support/fake_ptu.hpp"
#include "support/pseudo_terminal.hpp"

namespace as = activesense;
namespace fs = std::filesystem;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace test_fault_matrix {

// A base that accepts velocity commands and ignores them (reads and stop() reach the device).
class IgnoringBase final : public as::hw::Base {
 public:
  explicit IgnoringBase(as::hw::Base& inner) : inner_(inner) {}
  DeviceStatus command_velocity(const as::hw::BaseVelocity&, std::chrono::nanoseconds) override {
    return active() ? DeviceStatus::ok : DeviceStatus::not_active;
  }
  DeviceStatus read_odometry(as::hw::Odometry& odometry, as::hw::ReadingTime when,
                             std::chrono::nanoseconds timeout) override {
    return inner_.read_odometry(odometry, when, timeout);
  }
  DeviceStatus stop() noexcept override { return inner_.stop(); }

 private:
  as::hw::Base& inner_;
};

// A camera that misbehaves from world time `from` on (none until told): it delivers every frame
// twice (a driver that re-queues its buffer), stamps an hour early (the host's clock jumped
// back), or delivers noise (a broken sensor or cable).
enum class CameraFault { none, repeat, clock_back, garbage };
class FaultyCamera final : public as::hw::Camera {
 public:
  explicit FaultyCamera(as::hw::Camera& inner) : inner_(inner) {}
  CameraFault fault = CameraFault::none;
  as::core::Stamp from;
  DeviceStatus grab(as::hw::Frame& frame, std::chrono::nanoseconds timeout) override {
    if (!active()) return DeviceStatus::not_active;
    if (repeat_) {
      frame = *repeat_;
      repeat_.reset();
      return DeviceStatus::ok;
    }
    const DeviceStatus status = inner_.grab(frame, timeout);
    if (status != DeviceStatus::ok || fault == CameraFault::none || frame.stamp < from) return status;
    if (fault == CameraFault::repeat) repeat_ = frame;
    if (fault == CameraFault::clock_back) frame.stamp = frame.stamp - std::chrono::hours(1);
    if (fault == CameraFault::garbage) {
      frame.image = cv::Mat(frame.image.size(), frame.image.type());
      cv::randu(frame.image, 0, 256);
    }
    return DeviceStatus::ok;
  }

 private:
  as::hw::Camera& inner_;
  std::optional<as::hw::Frame> repeat_;
};

// A head whose readings turn to nonsense (NaN joint angles) from world time `from` on; with
// `stick`, stay at the reading of that time (a frozen encoder) while the head moves on; with
// `stall`, whose commands from then on move nothing (a stalled motor: the readings stay true).
// With `serial`, every command and read goes to that head too, whose failures are this head's
// (the joints stay the simulator's: they move what the cameras see), and at `from` the serial
// head's devices are spoiled by `spoil_serial`, once.
class NonsenseHead final : public as::hw::Head {
 public:
  explicit NonsenseHead(as::hw::Head& inner) : inner_(inner) {}
  std::optional<as::core::Stamp> from;
  bool stick = false, stall = false;
  as::hw::Head* serial = nullptr;
  std::function<void()> spoil_serial;
  const as::geometry::StereoHead<double>& geometry() const override { return inner_.geometry(); }
  DeviceStatus command(const as::geometry::HeadJointState<double>& goal, const as::hw::HeadSpeeds& speeds,
                       std::chrono::nanoseconds timeout) override {
    if (stall && from && last_stamp_ >= *from) return DeviceStatus::ok;
    if (serial) {
      if (const DeviceStatus status = serial->command(goal, speeds, timeout); status != DeviceStatus::ok) return status;
    }
    return inner_.command(goal, speeds, timeout);
  }
  DeviceStatus read_state(as::hw::HeadState& state, as::hw::ReadingTime when, std::chrono::nanoseconds timeout) override {
    const DeviceStatus status = inner_.read_state(state, when, timeout);
    if (status == DeviceStatus::ok) last_stamp_ = std::max(last_stamp_, state.stamp);
    if (serial) {
      if (status != DeviceStatus::ok) return status;
      if (spoil_serial && from && state.stamp >= *from) std::exchange(spoil_serial, nullptr)();
      as::hw::HeadState wire;
      return serial->read_state(wire, as::hw::ReadingTime::latest(), timeout);
    }
    if (status != DeviceStatus::ok || !from || state.stamp < *from || stall) return status;
    if (!stick) {
      state.joints.vergence_left_rad = std::numeric_limits<double>::quiet_NaN();
      return status;
    }
    if (!stuck_) stuck_ = state.joints;
    state.joints = *stuck_;
    state.moving = false;
    return status;
  }

 private:
  as::hw::Head& inner_;
  std::optional<as::geometry::HeadJointState<double>> stuck_;
  as::core::Stamp last_stamp_;
};

// The head of examples/config/head.yml (a FLIR PTU for the tilt, two Dynamixel servos for the
// vergences) on pseudo-terminals served by the fake PTU and servo bus, brought up: a serial head
// whose devices a test spoils mid-run (the PTU answering noise, the servos' adapter pulled out).
struct SerialHead {
  as::test::FakePtu ptu_device;
  as::test::FakeDynamixelBus servo_bus{{1, 2}};
  std::atomic<bool> ptu_garbage{false};
  as::test::PseudoTerminal ptu_line{[this](const std::vector<std::uint8_t>& in) {
    return ptu_garbage ? as::test::FakePtu::noise_reply() : ptu_device(in);
  }};
  as::test::PseudoTerminal servo_line{[this](const std::vector<std::uint8_t>& in) { return servo_bus(in); }};
  std::optional<as::head::ConfiguredHead> configured;
  SerialHead() {
    as::head::HeadConfig config = as::head::load_head_config(ACTIVESENSE_SOURCE_DIR "/examples/config/head.yml");
    REQUIRE(config.ptu);
    REQUIRE(config.dynamixel);
    config.ptu->port.path = ptu_line.path();
    config.dynamixel->port.path = servo_line.path();
    configured.emplace(config);
    REQUIRE(as::hw::bring_up(configured->head()) == DeviceStatus::ok);
  }
  as::hw::Head& head() { return configured->head(); }
};

// A run folder of its own (two recorded tasks may live at once).
fs::path unique_folder() {
  static int count = 0;
  return fs::temp_directory_path() / ("activesense_fault_" + std::to_string(::getpid()) + "_" + std::to_string(++count));
}

// The simulated robot with every device recorded into a fresh run folder, and the gripping task
// on the recording devices; `base` is the base the recorder wraps (the robot's by default).
struct RecordedTask {
  fs::path folder = unique_folder();
  as::sim::SimRobot robot{as::sim::WorldParameters{}};
  IgnoringBase ignoring{robot.base()};
  as::replay::RunWriter writer{(fs::remove_all(folder), folder)};
  FaultyCamera faulty_left{robot.left_camera()}, faulty_right{robot.right_camera()};
  NonsenseHead nonsense_head{robot.head()};
  as::replay::RecordingCamera left{faulty_left, writer, "camera_left"};
  as::replay::RecordingCamera right{faulty_right, writer, "camera_right"};
  as::replay::RecordingLens left_lens{robot.left_lens(), writer, "lens_left"};
  as::replay::RecordingLens right_lens{robot.right_lens(), writer, "lens_right"};
  as::replay::RecordingHead head{nonsense_head, writer, "head"};
  as::replay::RecordingBase base;
  as::replay::RecordingGripper gripper{robot.gripper(), writer, "gripper"};
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 1ms};
  as::classify::WaveletPoseClassifier classifier;
  as::task::GrippingTaskParameters parameters;

  explicit RecordedTask(bool base_ignores_commands = false)
      : base(base_ignores_commands ? static_cast<as::hw::Base&>(ignoring) : robot.base(), writer, "base") {
    for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&faulty_left, &faulty_right, &nonsense_head, &left,
                                                                    &right, &left_lens, &right_lens, &head, &base,
                                                                    &gripper}) {
      REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
    }
    parameters.head_in_base_m = as::sim::WorldParameters{}.robot.head_in_base_m;
  }
  ~RecordedTask() { fs::remove_all(folder); }

  const as::task::TaskReport& run(int frames) {
    as::grip::MonteCarloLearner<double> learner;
    learner.add_episode({{1, 0.0, 0.0, 5.0}});
    as::sim::OperatorParameters selection;
    selection.template_footprint_m = parameters.vision.template_footprint_m;
    selection.min_region_px = parameters.vision.min_template_px;
    selection.max_region_px = parameters.vision.tracking.template_px;
    auto selector = as::sim::operator_selection(robot, selection);
    if (after_selection) after_selection();
    task.emplace(as::task::TaskDevices{rig, base, gripper}, classifier, learner.policy(), std::move(selector),
                 parameters);
    task->on_frame = [this](const as::task::FrameRecord& record, const as::hw::StereoFrame&) {
      stamps.push_back(record.stamp);
    };
    return task->run(frames);
  }

  bool base_stopped() {
    const auto v = robot.world().odometry().velocity;
    return v.vx_m_s == 0.0 && v.vy_m_s == 0.0 && v.omega_rad_s == 0.0;
  }

  std::optional<as::task::GrippingTask> task;
  std::vector<as::core::Stamp> stamps;  ///< of the frames the task saw
  std::function<void()> after_selection;  ///< called once the operator has selected (world time has run)
};

// The statuses the replay camera gives, in order, until the end of the recording.
std::vector<DeviceStatus> replayed_frames(as::replay::RunReader& run, const std::string& camera) {
  as::replay::ReplayCamera replay(run, camera);
  REQUIRE(as::hw::bring_up(replay) == DeviceStatus::ok);
  std::vector<DeviceStatus> statuses;
  as::hw::Frame frame;
  for (DeviceStatus s; (s = replay.grab(frame, 1ms)) != DeviceStatus::end_of_stream;) statuses.push_back(s);
  return statuses;
}

// The run failed in the approach on `call` with `status`, and the base stands still.
void check_device_failure(RecordedTask& t, const as::task::TaskReport& report, as::task::DeviceCall call,
                          DeviceStatus status) {
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::device);
  CHECK(report.failure->call == call);
  CHECK(report.failure->status == status);
  CHECK(report.failure->phase == as::task::Phase::approach);
  CHECK(report.frames > 20);
  CHECK(t.base_stopped());
}

}  // namespace test_fault_matrix

TEST_CASE("fault matrix: a camera that stops delivering fails the run and stops the base and the recording replays the timeout") {
  test_fault_matrix::RecordedTask t;
  // A few seconds into the approach (the operator's selection takes the world's time before).
  t.after_selection = [&t] { t.robot.left_camera().inject_fault(DeviceStatus::timeout, t.robot.world().now() + 6s); };
  test_fault_matrix::check_device_failure(t, t.run(2000), as::task::DeviceCall::camera, DeviceStatus::timeout);
  // The recording reads back whole, its frames ok up to the timeout, which replays as a timeout.
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
  const auto statuses = test_fault_matrix::replayed_frames(run, "camera_left");
  REQUIRE(statuses.size() >= 20);
  CHECK(statuses.back() == DeviceStatus::timeout);
  CHECK(std::count(statuses.begin(), statuses.end(), DeviceStatus::ok) == std::ptrdiff_t(statuses.size() - 1));
  CHECK(run.next("base", "stop"));  // the task's stop reached the base and its record
}

TEST_CASE("fault matrix: a base whose odometry stops answering fails the run and stop still reaches it and the failure is recorded") {
  test_fault_matrix::RecordedTask t;
  t.after_selection = [&t] { t.robot.base().inject_fault(DeviceStatus::fault, t.robot.world().now() + 6s); };
  test_fault_matrix::check_device_failure(t, t.run(2000), as::task::DeviceCall::base_odometry, DeviceStatus::fault);
  as::replay::RunReader run(t.folder);
  as::replay::ReplayBase replay(run, "base");
  REQUIRE(as::hw::bring_up(replay) == DeviceStatus::ok);
  as::hw::Odometry odometry;
  DeviceStatus last = DeviceStatus::ok;
  for (DeviceStatus s; (s = replay.read_odometry(odometry, as::hw::ReadingTime::latest(), 1ms)) !=
                       DeviceStatus::end_of_stream;) {
    last = s;
  }
  CHECK(last == DeviceStatus::fault);  // the failed read is in the recording, replayed as such
}

TEST_CASE("fault matrix: a base that ignores its commands fails the run by the phase timeout and stands still") {
  test_fault_matrix::RecordedTask t(true);
  t.parameters.phase_timeout_s = 3.0;
  const auto& report = t.run(2000);
  REQUIRE(report.failure);
  CHECK(report.failure->cause == as::task::FailureCause::phase_timeout);
  CHECK(report.failure->phase == as::task::Phase::approach);
  CHECK(t.base_stopped());
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
  CHECK(run.next("base", "velocity"));  // the commands the base ignored are recorded
}

TEST_CASE("fault matrix: a camera that repeats every frame goes on, the repeats dropped, each frame seen once") {
  // Both cameras deliver each frame twice from the start of the approach; the rig drops the
  // repeated pairs (not after the last one delivered): the task sees every frame once, in order,
  // and runs on as a plain run does.
  test_fault_matrix::RecordedTask plain;
  const auto& expected = plain.run(300);
  test_fault_matrix::RecordedTask t;
  t.after_selection = [&t] {
    for (auto* camera : {&t.faulty_left, &t.faulty_right}) {
      camera->fault = test_fault_matrix::CameraFault::repeat;
      camera->from = t.robot.world().now();
    }
  };
  const auto& report = t.run(300);
  CHECK(report.frames == expected.frames);
  REQUIRE(report.failure.has_value() == expected.failure.has_value());
  if (expected.failure) CHECK(report.failure->cause == expected.failure->cause);  // the frame limit
  CHECK(report.last_phase == expected.last_phase);
  CHECK(t.rig.dropped_out_of_order() > 100);
  CHECK(plain.rig.dropped_out_of_order() == 0);
  REQUIRE(t.stamps.size() == std::size_t(report.frames));
  CHECK(std::adjacent_find(t.stamps.begin(), t.stamps.end(),
                           [](as::core::Stamp a, as::core::Stamp b) { return !(a < b); }) == t.stamps.end());
}

TEST_CASE("fault matrix: a clock that jumps back fails the run with too_old and stops the base") {
  test_fault_matrix::RecordedTask t;
  t.after_selection = [&t] {
    for (auto* camera : {&t.faulty_left, &t.faulty_right}) {
      camera->fault = test_fault_matrix::CameraFault::clock_back;
      camera->from = t.robot.world().now() + 6s;
    }
  };
  test_fault_matrix::check_device_failure(t, t.run(2000), as::task::DeviceCall::camera, DeviceStatus::too_old);
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
}

TEST_CASE("fault matrix: a camera that delivers noise loses the target and stops the base") {
  test_fault_matrix::RecordedTask t;
  t.after_selection = [&t] {
    t.faulty_left.fault = test_fault_matrix::CameraFault::garbage;
    t.faulty_left.from = t.robot.world().now() + 6s;
  };
  const auto& report = t.run(2000);
  REQUIRE(report.failure);
  // The right camera alone holds the target a little (one-camera updates), then the templates
  // taken again in the noise find nothing: lost, in the approach.
  CHECK(report.failure->cause == as::task::FailureCause::target_lost);
  CHECK(report.failure->phase == as::task::Phase::approach);
  CHECK(t.base_stopped());
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
}

TEST_CASE("fault matrix: a head whose joints read NaN fails the run as an invalid reading and stops the base") {
  test_fault_matrix::RecordedTask t;
  t.after_selection = [&t] { t.nonsense_head.from = t.robot.world().now() + 6s; };
  test_fault_matrix::check_device_failure(t, t.run(2000), as::task::DeviceCall::camera,
                                          DeviceStatus::invalid_reading);
  // The recording keeps the nonsense as the head gave it and replays it as an invalid reading.
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
  std::optional<as::replay::Record> last;
  while (auto record = run.next("head", "state")) last = record;
  REQUIRE(last);
  CHECK(last->fields.at(1) == "nan");
  as::replay::ReplayHead replay(run, "head");
  REQUIRE(as::hw::bring_up(replay) == DeviceStatus::ok);
  as::hw::HeadState state;
  CHECK(replay.read_state(state, as::hw::ReadingTime::at(as::core::Stamp(last->stamp_ns)), 1ms) ==
        DeviceStatus::invalid_reading);
}

namespace test_fault_matrix {

// A recorded run whose head fails 2 s after the selection (`stall`: its motors; otherwise its
// encoders freeze), with or without the head-follow monitor.
const as::task::TaskReport& run_with_head_fault(RecordedTask& t, bool stall, bool watched = true) {
  if (!watched) t.parameters.head_follow.stall_s = 0.0;
  t.after_selection = [&t, stall] {
    (stall ? t.nonsense_head.stall : t.nonsense_head.stick) = true;
    t.nonsense_head.from = t.robot.world().now() + 2s;
  };
  return t.run(2000);
}

// The monitor ended the run in the approach, not before its second had passed and soon after.
void check_ended_by_the_monitor(RecordedTask& t, const as::task::TaskReport& report) {
  REQUIRE(report.failure);
  INFO("failure: " << report.failure_message());
  CHECK(report.failure->cause == as::task::FailureCause::head_not_following);
  CHECK(report.failure->phase == as::task::Phase::approach);
  REQUIRE_FALSE(t.stamps.empty());
  const double detected_after_s = as::core::seconds_between(*t.nonsense_head.from, t.stamps.back());
  CHECK(detected_after_s > 1.0);
  CHECK(detected_after_s < 4.0);
  CHECK(t.base_stopped());
}

}  // namespace test_fault_matrix

TEST_CASE("fault matrix: a head whose encoders stick fails the run as not following, and the base stops") {
  // The readings stay at those of 2 s into the approach while the head turns on: the gaze's
  // goals leave the frozen readings, and the head-follow monitor ends the run.
  test_fault_matrix::RecordedTask t;
  test_fault_matrix::check_ended_by_the_monitor(t, test_fault_matrix::run_with_head_fault(t, false));
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
}

TEST_CASE("fault matrix: a head whose motors stall fails the run as not following, naming the joint") {
  // From 2 s into the approach the head's commands move nothing; its readings stay true.
  test_fault_matrix::RecordedTask t;
  const auto& report = test_fault_matrix::run_with_head_fault(t, true);
  test_fault_matrix::check_ended_by_the_monitor(t, report);
  // Without the monitor (the paper's robot) the stall goes unnoticed: the run goes on.
  test_fault_matrix::RecordedTask unwatched;
  const auto& unwatched_report = test_fault_matrix::run_with_head_fault(unwatched, true, false);
  REQUIRE(unwatched_report.failure);
  INFO("without the monitor: " << unwatched_report.failure_message());
  CHECK(unwatched_report.failure->cause != as::task::FailureCause::head_not_following);
  CHECK(unwatched_report.frames > report.frames);
}

namespace test_fault_matrix {

// A recorded run on the serial head whose devices `spoil` spoils 2 s into the approach.
const as::task::TaskReport& run_with_serial_fault(RecordedTask& t, SerialHead& serial, std::function<void()> spoil) {
  t.nonsense_head.serial = &serial.head();
  t.after_selection = [&t, spoil = std::move(spoil)] {
    t.nonsense_head.from = t.robot.world().now() + 2s;
    t.nonsense_head.spoil_serial = spoil;
  };
  return t.run(2000);
}

}  // namespace test_fault_matrix

TEST_CASE("fault matrix: a serial head whose PTU answers noise mid-run fails the run as an invalid reading") {
  // The serial rows inside a task run: the head's every read and command also crosses the
  // pseudo-terminals to the fake PTU and servos (the joints stay the simulator's).
  test_fault_matrix::SerialHead serial;
  test_fault_matrix::RecordedTask t;
  const auto& report = test_fault_matrix::run_with_serial_fault(t, serial, [&serial] { serial.ptu_garbage = true; });
  INFO(report.failure_message() << "; the head: " << serial.configured->last_error());
  test_fault_matrix::check_device_failure(t, report, as::task::DeviceCall::camera, DeviceStatus::invalid_reading);
  CHECK_THAT(serial.configured->last_error(), Catch::Contains("ptu"));
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
}

TEST_CASE("fault matrix: a serial head whose servos' adapter is pulled out mid-run fails the run as a fault") {
  test_fault_matrix::SerialHead serial;
  test_fault_matrix::RecordedTask t;
  const auto& report = test_fault_matrix::run_with_serial_fault(t, serial, [&serial] { serial.servo_line.hang_up(); });
  INFO(report.failure_message() << "; the head: " << serial.configured->last_error());
  test_fault_matrix::check_device_failure(t, report, as::task::DeviceCall::camera, DeviceStatus::fault);
  CHECK_THAT(serial.configured->last_error(), Catch::Contains(serial.servo_line.path()));
  as::replay::RunReader run(t.folder);
  CHECK_FALSE(run.incomplete_tail());
}
