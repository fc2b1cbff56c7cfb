// head_bringup: brings up a real head from its configuration file (adapters/head) and moves
// each joint through (a fraction of) its limits and back, printing the joint readings at every
// stop, so that directions, zeros and limits can be checked before the task runs
// (docs/bring-up.md).
//
//   head_bringup CONFIG [--fraction F] [--tilt-speed-deg-s S] [--vergence-speed-deg-s S]
//                [--settle-timeout-s T]
#include <cstdio>

#include <CLI/CLI.hpp>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/head/head_config.hpp"
#include "activesense/head/limit_sweep.hpp"
#include "program.hpp"

namespace as = activesense;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Bring up a configured stereo head: sweep each joint through its limits and print the readings"};
  std::string config_file;
  double fraction = 0.8, tilt_speed_deg_s = 0.0, vergence_speed_deg_s = 0.0, settle_timeout_s = 10.0;
  app.add_option("config", config_file, "head configuration (see examples/config/head.yml)")->required();
  app.add_option("--fraction", fraction, "how far towards each limit, (0, 1]")->check(CLI::Range(0.01, 1.0));
  app.add_option("--tilt-speed-deg-s", tilt_speed_deg_s, "tilt speed (0: the device's default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--vergence-speed-deg-s", vergence_speed_deg_s, "vergence speed (0: the device's default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--settle-timeout-s", settle_timeout_s, "longest wait for one stop")->check(CLI::PositiveNumber);
  if (const auto status = program::parse(app, argc, argv)) return *status;

  as::head::HeadConfig config;
  try {
    config = as::head::load_head_config(config_file);
  } catch (const as::core::ParseError& e) {
    std::fprintf(stderr, "head_bringup: %s\n", e.what());
    return program::run_failed;
  }
  as::head::ConfiguredHead configured(config);
  as::hw::Head& head = configured.head();
  const as::hw::DeviceStatus up = as::hw::bring_up(head);
  if (up != as::hw::DeviceStatus::ok) {
    std::fprintf(stderr, "head_bringup: bring-up failed (%s): %s\n", as::hw::to_string(up),
                 configured.last_error().c_str());
    return 1;
  }
  const auto deg = [](double rad) { return as::core::rad_to_deg(rad); };
  std::printf("head up: baseline %.3f m, tilt [%.1f, %.1f] deg, vergence [%.1f, %.1f] deg\n", config.baseline_m,
              deg(head.limits().tilt_min_rad), deg(head.limits().tilt_max_rad), deg(head.limits().vergence_min_rad),
              deg(head.limits().vergence_max_rad));
  std::printf("%-15s %10s %10s %10s   %10s %10s %10s %8s\n", "joint", "goal tilt", "left", "right", "read tilt", "left",
              "right", "time s");
  as::head::SweepSettings settings;
  settings.fraction = fraction;
  settings.speeds = {as::core::deg_to_rad(tilt_speed_deg_s), as::core::deg_to_rad(vergence_speed_deg_s)};
  settings.settle_timeout = std::chrono::milliseconds(static_cast<long>(settle_timeout_s * 1000.0));
  const as::hw::DeviceStatus status = as::head::sweep_limits(head, settings, [&](const as::head::SweepStop& stop) {
    std::printf("%-15s %10.2f %10.2f %10.2f   %10.2f %10.2f %10.2f %8.2f\n", stop.joint.c_str(), deg(stop.goal.tilt_rad),
                deg(stop.goal.vergence_left_rad), deg(stop.goal.vergence_right_rad), deg(stop.reached.tilt_rad),
                deg(stop.reached.vergence_left_rad), deg(stop.reached.vergence_right_rad), stop.seconds);
    std::fflush(stdout);
  });
  head.deactivate();
  if (status != as::hw::DeviceStatus::ok) {
    std::fprintf(stderr, "head_bringup: the sweep stopped (%s): %s\n", as::hw::to_string(status),
                 configured.last_error().c_str());
    return 1;
  }
  std::printf("sweep complete: every stop reached\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("head_bringup", [&] { return run(argc, argv); });
}
