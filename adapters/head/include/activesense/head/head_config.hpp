#pragma once
/// \file
/// The head configuration file: which device drives the paper's tilt and each vergence axis
/// (section 2.1, Fig. 1), on which serial port, with which direction and zero, and the head's
/// geometry and limits. Plain YAML (or JSON; core/yaml_file.hpp), units in the keys:
///
///     format: activesense-head
///     format_version: 1
///     baseline_m: 0.30
///     tilt_min_deg: -45
///     tilt_max_deg: 30
///     vergence_min_deg: -30
///     vergence_max_deg: 30
///     ptu: { port: "/dev/ttyUSB0", baud_rate: 9600, reply_timeout_ms: 500 }
///     dynamixel: { port: "/dev/ttyUSB1", baud_rate: 1000000, reply_timeout_ms: 100 }
///     tilt: { device: ptu, axis: tilt, sign: 1, offset_deg: 0 }
///     vergence_left: { device: dynamixel, id: 1, sign: 1, offset_deg: 0 }
///     vergence_right: { device: dynamixel, id: 2, sign: -1, offset_deg: 0 }
///
/// Any joint may be on either device; a device section is needed only when a joint uses it.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "activesense/dynamixel/servo_joint.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/hw/joint_head.hpp"
#include "activesense/ptu/ptu_joint.hpp"
#include "activesense/serial/serial_port.hpp"

namespace activesense::head {

/// A serial device's port.
struct SerialDeviceConfig {
  serial::SerialSettings port;
  std::chrono::milliseconds reply_timeout{100};
};

/// The device behind one joint.
enum class JointDevice { ptu, dynamixel };

/// One joint: its device, which axis or servo, and its mapping onto the head's angle.
struct JointConfig {
  JointDevice device = JointDevice::ptu;
  ptu::PtuAxis ptu_axis = ptu::PtuAxis::tilt;  ///< for device == ptu
  std::uint8_t servo_id = 1;                   ///< for device == dynamixel
  hw::JointMapping mapping;
};

/// The whole file.
struct HeadConfig {
  double baseline_m = 0.0;
  geometry::HeadJointLimits<double> limits;
  std::optional<SerialDeviceConfig> ptu, dynamixel;
  JointConfig tilt, vergence_left, vergence_right;
};

/// Reads and checks a head configuration. Throws core::ParseError naming the file and the key
/// for a missing or unreadable file, a missing key, a value of the wrong kind, an unknown
/// device or axis, a sign other than +-1, a servo id outside 0..252, an unsupported baud rate,
/// a reply timeout that is not a whole number of milliseconds in [1, 600000], an empty port, a
/// limit or offset beyond +-360 degrees, a joint on a device without its section, two joints on
/// the same axis or servo, or limits or baseline the head geometry rejects; any exception of
/// OpenCV's parser becomes a ParseError too.
HeadConfig load_head_config(const std::string& file);

/// The devices a configuration names, opened on their ports, and the head on them. The ports
/// open at configure() of head(); nothing is touched at construction. Not copyable.
class ConfiguredHead {
 public:
  explicit ConfiguredHead(const HeadConfig& config);
  ConfiguredHead(const ConfiguredHead&) = delete;
  ConfiguredHead& operator=(const ConfiguredHead&) = delete;

  hw::Head& head() { return *head_; }
  /// The PTU and the servo bus, when the configuration has them (for diagnostics).
  ptu::PtuProtocol* ptu() { return ptu_.get(); }
  dynamixel::DynamixelBus* dynamixel() { return bus_.get(); }
  /// The last error of the devices, for messages after a failed call.
  std::string last_error() const;

 private:
  hw::Joint& make_joint(const JointConfig& joint);

  std::unique_ptr<serial::SerialPort> ptu_port_, bus_port_;
  std::unique_ptr<ptu::PtuProtocol> ptu_;
  std::unique_ptr<dynamixel::DynamixelBus> bus_;
  std::vector<std::unique_ptr<hw::Joint>> joints_;
  std::unique_ptr<hw::JointHead> head_;
};

}  // namespace activesense::head
