#pragma once
/// \file
/// ROBOTIS Dynamixel Protocol 2.0 packets (e-manual, "Protocol 2.0"): header FF FF FD 00, ID,
/// a 16-bit little-endian length (instruction, parameters and CRC), the instruction, parameters,
/// and the CRC-16 (polynomial 0x8005, initial value 0, not reflected) of everything before it.
/// Inside the instruction and parameters, any FF FF FD is followed by a stuffed FD, which the
/// length and the CRC count and the receiver removes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace activesense::dynamixel {

/// Instruction codes.
enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reboot = 0x08,
  status = 0x55,
  sync_read = 0x82,
  sync_write = 0x83,
};

inline constexpr std::uint8_t broadcast_id = 0xFE;

/// The protocol's CRC-16 over `size` bytes, continuing from `crc`.
std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0);

/// A whole packet, stuffed, with length and CRC: `body` follows the instruction byte (an
/// instruction's parameters, or a status packet's error byte and parameters).
std::vector<std::uint8_t> encode_packet(std::uint8_t id, Instruction instruction, const std::vector<std::uint8_t>& body);

/// A received packet of either kind, its body unstuffed.
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::vector<std::uint8_t> body;
};

/// A status packet's fields.
struct StatusPacket {
  std::uint8_t id = 0;
  std::uint8_t error = 0;  ///< bit 7: hardware alert; bits 0-6: the error number (0 = none)
  std::vector<std::uint8_t> parameters;

  bool alert() const { return (error & 0x80) != 0; }
  int error_number() const { return error & 0x7F; }
};

/// The status fields of a packet; false when it is not a status packet or has no error byte.
bool to_status(const Packet& packet, StatusPacket& status);

/// What the servo's error number means ("result fail", "instruction error", ...).
std::string error_text(int error_number);

/// Reassembles packets from a byte stream (the bus master reads status packets with it, a
/// simulated servo instruction packets): skips bytes before a header, rejects packets whose CRC
/// does not match or whose length is impossible, and keeps a partial packet until the rest
/// arrives.
class PacketParser {
 public:
  enum class Result { incomplete, packet, crc_error, malformed };

  void feed(const std::uint8_t* data, std::size_t size) { buffer_.insert(buffer_.end(), data, data + size); }
  /// Takes the next packet out of what was fed. On crc_error / malformed the bad packet's
  /// header is dropped, so the next call looks for the next header.
  Result next(Packet& packet);
  void clear() { buffer_.clear(); }
  std::size_t buffered() const { return buffer_.size(); }

 private:
  std::vector<std::uint8_t> buffer_;
};

/// Little-endian helpers for control-table values.
std::vector<std::uint8_t> little_endian(std::uint32_t value, int bytes);
std::uint32_t from_little_endian(const std::uint8_t* data, int bytes);

}  // namespace activesense::dynamixel
