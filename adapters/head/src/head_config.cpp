#include "activesense/head/head_config.hpp"

#include <cmath>
#include <set>
#include <utility>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/core/yaml_file.hpp"

namespace activesense::head {
namespace {

// Limits and offsets beyond a full turn are mistakes (a value in radians, a missing sign).
constexpr double max_angle_deg = 360.0;
constexpr double max_timeout_ms = 600000.0;
constexpr double max_baud = 1e8;

class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const { throw core::ParseError(file_, 0, reason); }
  core::FileKey at(const std::string& where) const { return {file_, where}; }

  SerialDeviceConfig device(const YAML::Node& node, const std::string& name, int default_timeout_ms) const {
    if (!node.IsMap()) fail("'" + name + "' must be a map with port and baud_rate");
    const core::FileKey key = at(name + ".");
    SerialDeviceConfig config;
    config.port.path = key.text(node, "port", true);
    const int baud = key.integer(node, "baud_rate", 1, int(max_baud));
    if (!serial::supported_baud_rate(baud)) {
      key.fail("baud_rate", std::to_string(baud) + " is not a supported baud rate");
    }
    config.port.baud_rate = baud;
    config.reply_timeout = std::chrono::milliseconds(
        key.has(node, "reply_timeout_ms") ? key.integer(node, "reply_timeout_ms", 1, int(max_timeout_ms)) : default_timeout_ms);
    return config;
  }

  JointConfig joint(const YAML::Node& root, const std::string& name) const {
    const YAML::Node node = at("").child(root, name);
    if (!node.IsMap()) fail("'" + name + "' must be a map with device, sign and offset_deg");
    const core::FileKey key = at(name + ".");
    JointConfig config;
    const std::string device = key.text(node, "device");
    if (device == "ptu") {
      config.device = JointDevice::ptu;
      const std::string axis = key.text(node, "axis");
      if (axis == "tilt") {
        config.ptu_axis = ptu::PtuAxis::tilt;
      } else if (axis == "pan") {
        config.ptu_axis = ptu::PtuAxis::pan;
      } else {
        key.fail("axis", "must be tilt or pan, got '" + axis + "'");
      }
    } else if (device == "dynamixel") {
      config.device = JointDevice::dynamixel;
      config.servo_id = static_cast<std::uint8_t>(key.integer(node, "id", 0, 252));
    } else {
      key.fail("device", "must be ptu or dynamixel, got '" + device + "'");
    }
    config.mapping.sign = key.has(node, "sign") ? key.finite(node, "sign") : 1.0;
    if (config.mapping.sign != 1.0 && config.mapping.sign != -1.0) key.fail("sign", "must be 1 or -1");
    config.mapping.offset_rad = core::deg_to_rad(key.number_or(node, "offset_deg", 0.0, -max_angle_deg, max_angle_deg));
    return config;
  }

 private:
  const std::string& file_;
};

HeadConfig read_head_config(const YAML::Node& root, const std::string& file) {
  const Reader read(file);
  const core::FileKey top = read.at("");
  if (!top.has(root, "format") || top.text(root, "format") != "activesense-head") read.fail("not an activesense-head file");
  if (top.number(root, "format_version", -1e9, 1e9) != 1) read.fail("format_version must be 1");
  HeadConfig config;
  config.baseline_m = top.finite(root, "baseline_m");
  const auto angle = [&](const char* name) { return core::deg_to_rad(top.number(root, name, -max_angle_deg, max_angle_deg)); };
  config.limits.tilt_min_rad = angle("tilt_min_deg");
  config.limits.tilt_max_rad = angle("tilt_max_deg");
  config.limits.vergence_min_rad = angle("vergence_min_deg");
  config.limits.vergence_max_rad = angle("vergence_max_deg");
  try {
    geometry::StereoHead<double> check(config.baseline_m, config.limits);
  } catch (const core::InvalidArgument& e) {
    read.fail(std::string("head geometry: ") + e.what());
  }
  if (top.has(root, "ptu")) config.ptu = read.device(root["ptu"], "ptu", 500);
  if (top.has(root, "dynamixel")) config.dynamixel = read.device(root["dynamixel"], "dynamixel", 100);
  config.tilt = read.joint(root, "tilt");
  config.vergence_left = read.joint(root, "vergence_left");
  config.vergence_right = read.joint(root, "vergence_right");
  std::set<std::pair<int, int>> used;
  for (const auto& [name, joint] : {std::pair{"tilt", &config.tilt}, std::pair{"vergence_left", &config.vergence_left},
                                    std::pair{"vergence_right", &config.vergence_right}}) {
    const bool on_ptu = joint->device == JointDevice::ptu;
    if (on_ptu && !config.ptu) read.fail(std::string("'") + name + "' is on the ptu, but there is no 'ptu' section");
    if (!on_ptu && !config.dynamixel) {
      read.fail(std::string("'") + name + "' is on a dynamixel servo, but there is no 'dynamixel' section");
    }
    const std::pair<int, int> key{on_ptu ? 0 : 1, on_ptu ? int(joint->ptu_axis) : int(joint->servo_id)};
    if (!used.insert(key).second) read.fail(std::string("'") + name + "' uses an axis or servo another joint uses");
  }
  return config;
}

}  // namespace

HeadConfig load_head_config(const std::string& file) {
  return core::read_yaml_file(file, [&](const YAML::Node& root) { return read_head_config(root, file); });
}

ConfiguredHead::ConfiguredHead(const HeadConfig& config) {
  if (config.ptu) {
    ptu_port_ = std::make_unique<serial::SerialPort>(config.ptu->port);
    ptu::PtuTimeouts timeouts;
    timeouts.reply = config.ptu->reply_timeout;
    ptu_ = std::make_unique<ptu::PtuProtocol>(*ptu_port_, timeouts);
  }
  if (config.dynamixel) {
    bus_port_ = std::make_unique<serial::SerialPort>(config.dynamixel->port);
    bus_ = std::make_unique<dynamixel::DynamixelBus>(*bus_port_, config.dynamixel->reply_timeout);
  }
  hw::HeadJoints joints;
  joints.tilt = &make_joint(config.tilt);
  joints.vergence_left = &make_joint(config.vergence_left);
  joints.vergence_right = &make_joint(config.vergence_right);
  joints.tilt_mapping = config.tilt.mapping;
  joints.vergence_left_mapping = config.vergence_left.mapping;
  joints.vergence_right_mapping = config.vergence_right.mapping;
  head_ = std::make_unique<hw::JointHead>(geometry::StereoHead<double>(config.baseline_m, config.limits), joints);
}

hw::Joint& ConfiguredHead::make_joint(const JointConfig& joint) {
  if (joint.device == JointDevice::ptu) {
    core::require(ptu_ != nullptr, "ptu", 0, "section is needed by a joint on the ptu");
    joints_.push_back(std::make_unique<ptu::PtuJoint>(*ptu_, joint.ptu_axis));
  } else {
    core::require(bus_ != nullptr, "dynamixel", 0, "section is needed by a joint on a servo");
    joints_.push_back(std::make_unique<dynamixel::ServoJoint>(*bus_, joint.servo_id));
  }
  return *joints_.back();
}

std::string ConfiguredHead::last_error() const {
  std::string text;
  for (const auto& [name, port] : {std::pair{"ptu", ptu_port_.get()}, std::pair{"dynamixel", bus_port_.get()}}) {
    if (port && !port->last_error().empty()) text += std::string(name) + " port: " + port->last_error() + "; ";
  }
  if (ptu_ && !ptu_->last_error().empty()) text += "ptu: " + ptu_->last_error() + "; ";
  if (bus_ && !bus_->last_error().empty()) text += "dynamixel: " + bus_->last_error() + "; ";
  return text.empty() ? "no device reported an error" : text.substr(0, text.size() - 2);
}

}  // namespace activesense::head
