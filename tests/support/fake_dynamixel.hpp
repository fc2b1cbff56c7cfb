#pragma once
// The device side of a Dynamixel Protocol 2.0 bus of X-series servos, for end-to-end tests:
// control tables, ping / read / write / sync read / sync write, EEPROM items writable only with
// torque off (else "access error"), and servos that move to their goal at a fixed speed.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <vector>

#include "activesense/dynamixel/control_table.hpp"
#include "activesense/dynamixel/packet.hpp"

namespace activesense::test {

class FakeDynamixelBus {
 public:
  /// Servos `ids`, each at the centre (2048), limits 1024..3072, moving `steps_per_s` when enabled.
  explicit FakeDynamixelBus(std::vector<std::uint8_t> ids, double steps_per_s = 4000.0) : steps_per_s_(steps_per_s) {
    namespace x = dynamixel::xseries;
    for (const std::uint8_t id : ids) {
      Servo& servo = servos_[id];
      set(servo, x::max_position_limit, 3072);
      set(servo, x::min_position_limit, 1024);
      set(servo, x::operating_mode, 3);
      set(servo, x::present_position, 2048);
      set(servo, x::goal_position, 2048);
      servo.position = 2048;
    }
  }

  std::vector<std::uint8_t> operator()(const std::vector<std::uint8_t>& input) {
    std::lock_guard<std::mutex> lock(mutex_);
    parser_.feed(input.data(), input.size());
    std::vector<std::uint8_t> out;
    dynamixel::Packet packet;
    for (;;) {
      const auto result = parser_.next(packet);
      if (result == dynamixel::PacketParser::Result::incomplete) break;
      if (result != dynamixel::PacketParser::Result::packet) continue;
      const std::vector<std::uint8_t> reply = execute(packet);
      for (const std::uint8_t byte : reply) out.push_back(byte);
    }
    return out;
  }

  std::uint32_t value(std::uint8_t id, dynamixel::xseries::Item item) {
    std::lock_guard<std::mutex> lock(mutex_);
    return get(servos_.at(id), item);
  }

 private:
  struct Servo {
    std::array<std::uint8_t, 256> table{};
    double position = 2048;
    std::chrono::steady_clock::time_point updated = std::chrono::steady_clock::now();
  };

  static void set(Servo& servo, dynamixel::xseries::Item item, std::uint32_t value) {
    const auto bytes = dynamixel::little_endian(value, item.bytes);
    for (int i = 0; i < item.bytes; ++i) servo.table[item.address + i] = bytes[i];
  }
  static std::uint32_t get(const Servo& servo, dynamixel::xseries::Item item) {
    return dynamixel::from_little_endian(servo.table.data() + item.address, item.bytes);
  }

  void advance(Servo& servo) {
    namespace x = dynamixel::xseries;
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - servo.updated).count();
    servo.updated = now;
    if (get(servo, x::torque_enable) != 0) {
      const double goal = double(static_cast<std::int32_t>(get(servo, x::goal_position)));
      const double step = steps_per_s_ * dt;
      servo.position = std::fabs(goal - servo.position) <= step ? goal : servo.position + std::copysign(step, goal - servo.position);
    }
    set(servo, x::present_position, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(servo.position))));
    const double goal = double(static_cast<std::int32_t>(get(servo, x::goal_position)));
    set(servo, x::moving, get(servo, x::torque_enable) != 0 && std::fabs(goal - servo.position) > 0.5 ? 1 : 0);
  }

  static std::vector<std::uint8_t> status(std::uint8_t id, std::uint8_t error, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> body{error};
    for (const std::uint8_t byte : data) body.push_back(byte);
    return dynamixel::encode_packet(id, dynamixel::Instruction::status, body);
  }

  std::vector<std::uint8_t> read_reply(std::uint8_t id, std::size_t address, std::size_t length) {
    Servo& servo = servos_.at(id);
    advance(servo);
    if (address + length > servo.table.size()) return status(id, 0x04, {});
    return status(id, 0, {servo.table.begin() + static_cast<std::ptrdiff_t>(address),
                          servo.table.begin() + static_cast<std::ptrdiff_t>(address + length)});
  }

  // 0 or an error number.
  std::uint8_t write(std::uint8_t id, std::size_t address, const std::uint8_t* data, std::size_t length) {
    namespace x = dynamixel::xseries;
    Servo& servo = servos_.at(id);
    advance(servo);
    if (address + length > servo.table.size()) return 0x04;
    if (address < x::torque_enable.address && get(servo, x::torque_enable) != 0) return 0x07;  // EEPROM, torque on
    for (std::size_t i = 0; i < length; ++i) servo.table[address + i] = data[i];
    return 0;
  }

  std::vector<std::uint8_t> execute(const dynamixel::Packet& packet) {
    using dynamixel::Instruction;
    const auto& p = packet.body;
    const auto u16 = [&](std::size_t at) { return std::size_t(p[at]) | (std::size_t(p[at + 1]) << 8); };
    const bool known = servos_.count(packet.id) != 0;
    switch (static_cast<Instruction>(packet.instruction)) {
      case Instruction::ping:
        return known ? status(packet.id, 0, {0x06, 0x04, 0x26}) : std::vector<std::uint8_t>{};
      case Instruction::read:
        if (!known) return {};
        if (p.size() != 4) return status(packet.id, 0x05, {});
        return read_reply(packet.id, u16(0), u16(2));
      case Instruction::write:
        if (!known) return {};
        if (p.size() < 3) return status(packet.id, 0x05, {});
        return status(packet.id, write(packet.id, u16(0), p.data() + 2, p.size() - 2), {});
      case Instruction::sync_read: {
        std::vector<std::uint8_t> out;
        for (std::size_t i = 4; i < p.size(); ++i) {
          if (servos_.count(p[i]) == 0) continue;
          for (const std::uint8_t byte : read_reply(p[i], u16(0), u16(2))) out.push_back(byte);
        }
        return out;
      }
      case Instruction::sync_write: {
        const std::size_t length = u16(2);
        for (std::size_t i = 4; i + length < p.size(); i += 1 + length) {
          if (servos_.count(p[i]) != 0) write(p[i], u16(0), p.data() + i + 1, length);
        }
        return {};
      }
      default:
        return known ? status(packet.id, 0x02, {}) : std::vector<std::uint8_t>{};
    }
  }

  double steps_per_s_;
  std::map<std::uint8_t, Servo> servos_;
  dynamixel::PacketParser parser_;
  std::mutex mutex_;
};

}  // namespace activesense::test
