// A recorded run's run.log and frames (adapters/replay/player.hpp), with a fixed valid
// metadata.yml and two frame files (a PNG and a truncated one): only ParseError leaves RunReader;
// replaying what it accepted throws nothing, and every ok reading is usable: a frame has pixels,
// a lens state positive focal lengths and an image size, a head state and odometry finite values.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "activesense/replay/player.hpp"
#include "activesense/replay/run_format.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

namespace as = activesense;
namespace fs = std::filesystem;
using as::hw::DeviceStatus;

// The run folder of this process, with its metadata and frames written once, removed at exit.
struct RunFolder {
  fs::path path;
  ~RunFolder() {
    std::error_code error;
    fs::remove_all(path, error);
  }
};

fs::path run_folder() {
  static const RunFolder folder{[] {
    const fs::path f = fs::temp_directory_path() / ("activesense_fuzz_run_" + std::to_string(::getpid()));
    fs::create_directories(f / "frames");
    as::replay::RunMetadata metadata;
    metadata.software_version = "fuzz";
    metadata.lenses.emplace("lens_left", as::geometry::ZoomLensModel<double>::parametric({500, 500, 319.5, 239.5, 640, 480}, 4.0));
    as::replay::RunMetadata::HeadGeometry head;  // identity mounts
    head.baseline_m = 0.3;
    metadata.heads.emplace("head", head);
    as::replay::write_metadata(f / "metadata.yml", metadata);
    cv::imwrite((f / "frames/camera_left_00000001.png").string(), cv::Mat(2, 2, CV_8U, cv::Scalar(7)));
    std::ofstream(f / "frames/broken.png") << "\x89PNG\r\n";
    return f;
  }()};
  return folder.path;
}

template <typename Device>
bool up(Device& device) {
  return as::hw::bring_up(device) == DeviceStatus::ok;
}

void replay(as::replay::RunReader& run) {
  const auto ms = std::chrono::milliseconds(1);
  as::replay::ReplayCamera camera(run, "camera_left");
  as::replay::ReplayLens lens(run, "lens_left");
  as::replay::ReplayHead head(run, "head");
  as::replay::ReplayBase base(run, "base");
  as::replay::ReplayGripper gripper(run, "gripper");
  if (!up(camera) || !up(lens) || !up(head) || !up(base) || !up(gripper)) std::abort();
  as::hw::Frame frame;
  for (int i = 0; i < 64; ++i) {
    const DeviceStatus status = camera.grab(frame, ms);
    if (status == DeviceStatus::end_of_stream) break;
    if (status == DeviceStatus::ok) ACTIVESENSE_FUZZ_REQUIRE(!frame.image.empty());
  }
  const auto check_lens = [&](const as::hw::LensState& s) {
    ACTIVESENSE_FUZZ_REQUIRE(s.intrinsics.fx > 0 && s.intrinsics.fy > 0 && std::isfinite(s.intrinsics.fx));
    ACTIVESENSE_FUZZ_REQUIRE(s.intrinsics.width >= 1 && s.intrinsics.height >= 1);
  };
  for (const auto when : {as::hw::ReadingTime::latest(), as::hw::ReadingTime::at(as::core::Stamp(0)),
                          as::hw::ReadingTime::at(as::core::Stamp(1000000000))}) {
    as::hw::LensState lens_state;
    if (lens.read_state(lens_state, when, ms) == DeviceStatus::ok) check_lens(lens_state);
    as::hw::HeadState head_state;
    if (head.read_state(head_state, when, ms) == DeviceStatus::ok) {
      ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(head_state.joints.tilt_rad));
    }
    as::hw::Odometry odometry;
    if (base.read_odometry(odometry, when, ms) == DeviceStatus::ok) {
      ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(odometry.pose.x_m) && std::isfinite(odometry.velocity.vx_m_s));
    }
    as::hw::GripperState gripper_state;
    (void)gripper.read_state(gripper_state, when, ms);
  }
  (void)lens.command_position(100.0, ms);
  (void)head.command({0.0, 0.0, 0.0}, {1.0, 1.0}, ms);
  (void)base.command_velocity({0.1, 0.0, 0.0}, ms);
  (void)base.stop();
  (void)gripper.open(ms);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path folder = run_folder();
  {
    std::ofstream log(folder / "run.log", std::ios::binary | std::ios::trunc);
    log << as::replay::run_log_header << '\n';
    log.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  std::optional<as::replay::RunReader> run;
  if (!as::fuzz::loads([&] { run.emplace(folder); })) return 0;
  as::fuzz::replays_without_throwing("run", [&] { replay(*run); });
  return 0;
}
