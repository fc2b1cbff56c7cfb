// The FLIR PTU protocol (adapters/ptu) answered by a device that replies with the fuzz input:
// nothing throws; an initialised unit has resolutions in (0, 1 deg], position and speed limits
// of at most 1e9 steps in order; every position read is whole steps within 1e9, every joint
// reading finite and every status one of the documented ones.
#include <cmath>

#include "activesense/ptu/ptu_joint.hpp"
#include "activesense/ptu/ptu_protocol.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_transport.hpp"

namespace {

void check_axis(const activesense::ptu::PtuAxisInfo& info) {
  ACTIVESENSE_FUZZ_REQUIRE(info.resolution_rad > 0 && info.resolution_rad <= M_PI / 180 + 1e-15);
  ACTIVESENSE_FUZZ_REQUIRE(info.min_position < info.max_position);
  ACTIVESENSE_FUZZ_REQUIRE(std::labs(info.min_position) <= 1000000000L && std::labs(info.max_position) <= 1000000000L);
  ACTIVESENSE_FUZZ_REQUIRE(info.min_speed >= 0 && info.min_speed <= info.max_speed && info.max_speed <= 1000000000L);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  using as::ptu::PtuAxis;
  as::test::ScriptedTransport unit;
  as::fuzz::script_replies(unit, data, size);
  as::ptu::PtuTimeouts timeouts;
  timeouts.reply = std::chrono::milliseconds(1);
  as::ptu::PtuProtocol ptu(unit, timeouts);
  if (ptu.initialize() != as::hw::DeviceStatus::ok) return 0;
  check_axis(ptu.axis(PtuAxis::pan));
  check_axis(ptu.axis(PtuAxis::tilt));
  long steps = 0;
  if (ptu.position(PtuAxis::pan, steps) == as::hw::DeviceStatus::ok) ACTIVESENSE_FUZZ_REQUIRE(std::labs(steps) <= 1000000000L);
  double rad = 0;
  if (ptu.position_rad(PtuAxis::tilt, rad) == as::hw::DeviceStatus::ok) ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(rad));
  (void)ptu.set_position_rad(PtuAxis::pan, 0.1);
  (void)ptu.set_speed_rad_s(PtuAxis::tilt, 0.5);
  (void)ptu.await(std::chrono::milliseconds(1));
  as::ptu::PtuJoint joint(ptu, PtuAxis::tilt);
  if (joint.prepare() == as::hw::DeviceStatus::ok) {
    (void)joint.command(0.5 * (joint.min_rad() + joint.max_rad()), 0.2, std::chrono::milliseconds(1));
    as::hw::JointReading reading;
    if (joint.read(reading, std::chrono::milliseconds(1)) == as::hw::DeviceStatus::ok) {
      ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(reading.angle_rad));
    }
  }
  (void)ptu.halt();
  return 0;
}
