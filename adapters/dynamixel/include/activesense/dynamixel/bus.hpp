#pragma once
/// \file
/// A Dynamixel Protocol 2.0 bus master: ping, read, write, sync read and sync write over a
/// serial::ByteTransport (a U2D2 or any half-duplex adapter that echoes nothing).

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "activesense/dynamixel/packet.hpp"
#include "activesense/serial/byte_transport.hpp"

namespace activesense::dynamixel {

/// What ping() learns about a servo.
struct PingReply {
  std::uint16_t model_number = 0;
  std::uint8_t firmware_version = 0;
};

/// The bus. Every call waits for the addressed servos' status packets (up to `reply_timeout`);
/// a servo that reports an error gives `fault` with the error's text in last_error(), a packet
/// with a wrong CRC or length `invalid_reading`, silence `timeout`. A status with the alert bit
/// set (a hardware error: overload, overheating, ...) still delivers its data; alert() tells.
/// Not thread-safe.
class DynamixelBus {
 public:
  explicit DynamixelBus(serial::ByteTransport& transport,
                        std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(100))
      : transport_(transport), reply_timeout_(reply_timeout) {}

  /// Opens the transport (reconnects after a fault).
  hw::DeviceStatus open();
  bool is_open() const { return transport_.is_open(); }

  hw::DeviceStatus ping(std::uint8_t id, PingReply& reply);
  /// Reads `length` bytes at `address` of servo `id`.
  hw::DeviceStatus read(std::uint8_t id, std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& data);
  hw::DeviceStatus write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data);
  /// Reads the same `length` bytes at `address` of every servo in `ids`, in that order.
  hw::DeviceStatus sync_read(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                             std::vector<std::vector<std::uint8_t>>& data);
  /// Writes `data[i]` (each `length` bytes) at `address` of servo `ids[i]`; no servo answers.
  hw::DeviceStatus sync_write(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                              const std::vector<std::vector<std::uint8_t>>& data);

  /// Unsigned control-table values of 1, 2 or 4 bytes.
  hw::DeviceStatus read_value(std::uint8_t id, std::uint16_t address, int bytes, std::uint32_t& value);
  hw::DeviceStatus write_value(std::uint8_t id, std::uint16_t address, int bytes, std::uint32_t value);

  /// Whether the last status packet had the hardware-alert bit set.
  bool alert() const { return alert_; }
  const std::string& last_error() const { return last_error_; }

 private:
  hw::DeviceStatus send(std::uint8_t id, Instruction instruction, const std::vector<std::uint8_t>& parameters);
  hw::DeviceStatus receive(std::uint8_t id, StatusPacket& packet, std::chrono::steady_clock::time_point deadline);

  serial::ByteTransport& transport_;
  std::chrono::milliseconds reply_timeout_;
  PacketParser parser_;
  bool alert_ = false;
  std::string last_error_;
};

}  // namespace activesense::dynamixel
