#include "activesense/head/head_config.hpp"

#include <cmath>
#include <set>
#include <utility>

#include <opencv2/core.hpp>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"

namespace activesense::head {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& reason) const { throw core::ParseError(file_, 0, reason); }

  cv::FileNode child(const cv::FileNode& node, const std::string& key, const std::string& where) const {
    const cv::FileNode value = node[key];
    if (value.empty() || value.isNone()) fail("missing key '" + where + key + "'");
    return value;
  }
  double number(const cv::FileNode& node, const std::string& key, const std::string& where = "") const {
    const cv::FileNode value = child(node, key, where);
    if (!value.isReal() && !value.isInt()) fail("'" + where + key + "' must be a number");
    const double result = double(value);
    if (!std::isfinite(result)) fail("'" + where + key + "' must be finite");
    return result;
  }
  std::string text(const cv::FileNode& node, const std::string& key, const std::string& where = "") const {
    const cv::FileNode value = child(node, key, where);
    if (!value.isString()) fail("'" + where + key + "' must be a string");
    return std::string(value);
  }
  double number_or(const cv::FileNode& node, const std::string& key, double fallback, const std::string& where) const {
    return node[key].empty() ? fallback : number(node, key, where);
  }

  SerialDeviceConfig device(const cv::FileNode& node, const std::string& name, int default_timeout_ms) const {
    if (!node.isMap()) fail("'" + name + "' must be a map with port and baud_rate");
    SerialDeviceConfig config;
    config.port.path = text(node, "port", name + ".");
    const double baud = number(node, "baud_rate", name + ".");
    if (baud != std::floor(baud) || !serial::supported_baud_rate(int(baud))) {
      fail("'" + name + ".baud_rate' " + std::to_string(baud) + " is not a supported baud rate");
    }
    config.port.baud_rate = int(baud);
    const double timeout_ms = number_or(node, "reply_timeout_ms", default_timeout_ms, name + ".");
    if (!(timeout_ms > 0) || timeout_ms > 600000) fail("'" + name + ".reply_timeout_ms' must be in (0, 600000]");
    config.reply_timeout = std::chrono::milliseconds(std::lround(timeout_ms));
    return config;
  }

  JointConfig joint(const cv::FileNode& root, const std::string& name) const {
    const cv::FileNode node = child(root, name, "");
    if (!node.isMap()) fail("'" + name + "' must be a map with device, sign and offset_deg");
    const std::string where = name + ".";
    JointConfig config;
    const std::string device = text(node, "device", where);
    if (device == "ptu") {
      config.device = JointDevice::ptu;
      const std::string axis = text(node, "axis", where);
      if (axis == "tilt") {
        config.ptu_axis = ptu::PtuAxis::tilt;
      } else if (axis == "pan") {
        config.ptu_axis = ptu::PtuAxis::pan;
      } else {
        fail("'" + where + "axis' must be tilt or pan, got '" + axis + "'");
      }
    } else if (device == "dynamixel") {
      config.device = JointDevice::dynamixel;
      const double id = number(node, "id", where);
      if (id != std::floor(id) || id < 0 || id > 252) fail("'" + where + "id' must be an integer in 0..252");
      config.servo_id = static_cast<std::uint8_t>(id);
    } else {
      fail("'" + where + "device' must be ptu or dynamixel, got '" + device + "'");
    }
    config.mapping.sign = number_or(node, "sign", 1.0, where);
    if (config.mapping.sign != 1.0 && config.mapping.sign != -1.0) fail("'" + where + "sign' must be 1 or -1");
    config.mapping.offset_rad = core::deg_to_rad(number_or(node, "offset_deg", 0.0, where));
    return config;
  }

 private:
  std::string file_;
};

}  // namespace

HeadConfig load_head_config(const std::string& file) {
  const Reader read(file);
  cv::FileStorage fs;
  try {
    if (!fs.open(file, cv::FileStorage::READ)) read.fail("cannot be opened");
  } catch (const cv::Exception& e) {
    read.fail("malformed: " + e.msg);
  }
  const cv::FileNode root = fs.root();
  if (root["format"].empty() || std::string(root["format"]) != "activesense-head") read.fail("not an activesense-head file");
  if (read.number(root, "format_version") != 1) read.fail("format_version must be 1");
  HeadConfig config;
  config.baseline_m = read.number(root, "baseline_m");
  config.limits.tilt_min_rad = core::deg_to_rad(read.number(root, "tilt_min_deg"));
  config.limits.tilt_max_rad = core::deg_to_rad(read.number(root, "tilt_max_deg"));
  config.limits.vergence_min_rad = core::deg_to_rad(read.number(root, "vergence_min_deg"));
  config.limits.vergence_max_rad = core::deg_to_rad(read.number(root, "vergence_max_deg"));
  try {
    geometry::StereoHead<double> check(config.baseline_m, config.limits);
  } catch (const core::InvalidArgument& e) {
    read.fail(std::string("head geometry: ") + e.what());
  }
  if (!root["ptu"].empty()) config.ptu = read.device(root["ptu"], "ptu", 500);
  if (!root["dynamixel"].empty()) config.dynamixel = read.device(root["dynamixel"], "dynamixel", 100);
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
