#include <activesense/activesense.hpp>

#include <cmath>
#include <cstdio>

#ifdef CONSUMER_HAS_SIM
#include <activesense/sim/devices.hpp>
#endif
#ifdef CONSUMER_HAS_REPLAY
#include <activesense/replay/run_format.hpp>
#endif

int main() {
  const double wrapped = activesense::core::wrap_pi(3.0 * activesense::core::pi<double>);
  const Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 4.0;
  const auto log_det = activesense::core::log_det_spd(covariance);
  bool ok = std::abs(wrapped - activesense::core::pi<double>) < 1e-12 && log_det.ok() &&
            std::abs(log_det.value - 3.0 * std::log(4.0)) < 1e-12;
#ifdef CONSUMER_HAS_SIM
  activesense::sim::SimRobot robot({});
  activesense::hw::StereoFrame frame;
  ok = ok && robot.rig().grab(frame, std::chrono::milliseconds(100)) == activesense::hw::DeviceStatus::ok &&
       frame.left.cols == 640;
#endif
#ifdef CONSUMER_HAS_REPLAY
  ok = ok && activesense::replay::format_number(0.1) == "0.10000000000000001";
#endif
  std::printf("ActiveSense %d.%d.%d consumer: %s\n", activesense::version.major,
              activesense::version.minor, activesense::version.patch, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
