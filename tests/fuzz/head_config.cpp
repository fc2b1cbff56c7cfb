// The head configuration (adapters/head/head_config.hpp): only ParseError leaves
// load_head_config(); a configuration that loads has a positive finite baseline, ordered finite
// limits within a turn, supported baud rates, reply timeouts of 1 ms to 10 min, non-empty ports,
// signs of +-1 and offsets within a turn, and every joint on a device the file configures.
#include <cmath>
#include <optional>

#include "activesense/head/head_config.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

void check_device(const std::optional<activesense::head::SerialDeviceConfig>& device) {
  if (!device) return;
  ACTIVESENSE_FUZZ_REQUIRE(!device->port.path.empty());
  ACTIVESENSE_FUZZ_REQUIRE(activesense::serial::supported_baud_rate(device->port.baud_rate));
  ACTIVESENSE_FUZZ_REQUIRE(device->reply_timeout.count() >= 1 && device->reply_timeout.count() <= 600000);
}

void check_joint(const activesense::head::JointConfig& joint, const activesense::head::HeadConfig& config) {
  ACTIVESENSE_FUZZ_REQUIRE(joint.mapping.sign == 1.0 || joint.mapping.sign == -1.0);
  ACTIVESENSE_FUZZ_REQUIRE(std::fabs(joint.mapping.offset_rad) <= 2 * M_PI + 1e-12);
  ACTIVESENSE_FUZZ_REQUIRE(joint.device == activesense::head::JointDevice::ptu ? bool(config.ptu)
                                                                                : bool(config.dynamixel));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("head.yml", data, size);
  as::head::HeadConfig config;
  if (!as::fuzz::loads([&] { config = as::head::load_head_config(file); })) return 0;
  ACTIVESENSE_FUZZ_REQUIRE(config.baseline_m > 0 && std::isfinite(config.baseline_m));
  const auto& l = config.limits;
  for (const double limit : {l.tilt_min_rad, l.tilt_max_rad, l.vergence_min_rad, l.vergence_max_rad}) {
    ACTIVESENSE_FUZZ_REQUIRE(std::fabs(limit) <= 2 * M_PI + 1e-12);
  }
  ACTIVESENSE_FUZZ_REQUIRE(l.tilt_min_rad < l.tilt_max_rad && l.vergence_min_rad < l.vergence_max_rad);
  check_device(config.ptu);
  check_device(config.dynamixel);
  for (const auto* joint : {&config.tilt, &config.vergence_left, &config.vergence_right}) check_joint(*joint, config);
  return 0;
}
