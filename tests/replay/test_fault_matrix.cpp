// The device fault matrix (docs/reliability.md): the gripping task on the simulated robot, every
// device recorded, with one device failing mid-run. For each fault: the run's status, the base
// stopped, and the recording intact up to the fault (read back, the failure replayed as such).
#include <functional>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>

#include <unistd.h>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/replay/player.hpp"
#include "activesense/replay/recorder.hpp"
#include "activesense/sim/devices.hpp"
#include "activesense/sim/operator.hpp"
#include "activesense/task/gripping_task.hpp"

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

// The simulated robot with every device recorded into a fresh run folder, and the gripping task
// on the recording devices; `base` is the base the recorder wraps (the robot's by default).
struct RecordedTask {
  fs::path folder = fs::temp_directory_path() / ("activesense_fault_" + std::to_string(::getpid()));
  as::sim::SimRobot robot{as::sim::WorldParameters{}};
  IgnoringBase ignoring{robot.base()};
  as::replay::RunWriter writer{(fs::remove_all(folder), folder)};
  as::replay::RecordingCamera left{robot.left_camera(), writer, "camera_left"};
  as::replay::RecordingCamera right{robot.right_camera(), writer, "camera_right"};
  as::replay::RecordingLens left_lens{robot.left_lens(), writer, "lens_left"};
  as::replay::RecordingLens right_lens{robot.right_lens(), writer, "lens_right"};
  as::replay::RecordingHead head{robot.head(), writer, "head"};
  as::replay::RecordingBase base;
  as::replay::RecordingGripper gripper{robot.gripper(), writer, "gripper"};
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 1ms};
  as::classify::WaveletPoseClassifier classifier;
  as::task::GrippingTaskParameters parameters;

  explicit RecordedTask(bool base_ignores_commands = false)
      : base(base_ignores_commands ? static_cast<as::hw::Base&>(ignoring) : robot.base(), writer, "base") {
    for (as::hw::Device* d :
         std::initializer_list<as::hw::Device*>{&left, &right, &left_lens, &right_lens, &head, &base, &gripper}) {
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
    return task->run(frames);
  }

  bool base_stopped() {
    const auto v = robot.world().odometry().velocity;
    return v.vx_m_s == 0.0 && v.vy_m_s == 0.0 && v.omega_rad_s == 0.0;
  }

  std::optional<as::task::GrippingTask> task;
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
