// replay_info: what a recorded run folder holds (docs/replay.md), read as a replay reads it:
// the software and configuration that recorded it, the devices' calibrations, and per device
// and kind how many records there are, with which statuses, over which stretch of time. A run
// whose recorder was killed is read to its last whole record, and says so. Ends with 1, naming
// the file, the line and the reason, when the folder cannot be replayed.
//
//   replay_info RUN_FOLDER [--verify-frames]
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "activesense/replay/player.hpp"
#include "program.hpp"

namespace as = activesense;

namespace {

std::string seconds_between(std::int64_t from_ns, std::int64_t to_ns) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f-%.3f s", 1e-9 * double(from_ns), 1e-9 * double(to_ns));
  return text;
}

int run(int argc, char** argv) {
  CLI::App app{"What a recorded run folder holds, read as a replay reads it"};
  std::string folder;
  bool verify_frames = false;
  app.add_option("run_folder", folder, "the run folder (metadata.yml, run.log, frames/)")->required();
  app.add_flag("--verify-frames", verify_frames, "decode every frame file as well");
  if (const auto status = program::parse(app, argc, argv)) return *status;

  const as::replay::RunReader run(folder);
  const auto& metadata = run.metadata();
  std::printf("run folder: %s (recorded by ActiveSense %s)\n", folder.c_str(), metadata.software_version.c_str());
  for (const auto& [key, value] : metadata.configuration) std::printf("  %s: %s\n", key.c_str(), value.c_str());
  for (const auto& [device, lens] : metadata.lenses) {
    std::printf("lens %s: %zu table positions, %.0f-%.0f px, %dx%d%s\n", device.c_str(), lens.table().size(),
                lens.min_focal_px(), lens.max_focal_px(), lens.width(), lens.height(),
                lens.has_distortion() ? ", with distortion" : "");
  }
  for (const auto& [device, head] : metadata.heads) {
    std::printf("head %s: baseline %.3f m\n", device.c_str(), head.baseline_m);
  }
  std::printf("run.log: %zu records%s\n", run.record_count(),
              run.incomplete_tail() ? ", then an incomplete one (the recorder stopped while writing it): dropped" : "");
  std::printf("  %-14s %-10s %8s %8s  %-22s %s\n", "device", "kind", "records", "ok", "time", "failed");
  for (const auto& [key, tally] : run.tallies()) {
    std::string failed;
    for (const auto& [status, count] : tally.by_status) {
      if (status == as::hw::DeviceStatus::ok) continue;
      failed += (failed.empty() ? "" : ", ") + std::string(as::hw::to_string(status)) + " " + std::to_string(count);
    }
    std::printf("  %-14s %-10s %8zu %8zu  %-22s %s\n", key.first.c_str(), key.second.c_str(), tally.total(),
                tally.count(as::hw::DeviceStatus::ok), seconds_between(tally.first_stamp_ns, tally.last_stamp_ns).c_str(),
                failed.empty() ? "-" : failed.c_str());
  }
  if (verify_frames) {
    run.verify_frames();
    std::printf("frames: every frame file decodes\n");
  }
  return program::success;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("replay_info", [&] { return run(argc, argv); });
}
