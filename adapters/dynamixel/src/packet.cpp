#include "activesense/dynamixel/packet.hpp"

#include <algorithm>
#include <array>

namespace activesense::dynamixel {
namespace {

constexpr std::array<std::uint8_t, 4> header{0xFF, 0xFF, 0xFD, 0x00};

// The table of the polynomial 0x8005, computed once.
const std::array<std::uint16_t, 256>& crc_table() {
  static const std::array<std::uint16_t, 256> table = [] {
    std::array<std::uint16_t, 256> t{};
    for (unsigned i = 0; i < 256; ++i) {
      std::uint16_t crc = static_cast<std::uint16_t>(i << 8);
      for (int bit = 0; bit < 8; ++bit) {
        crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x8005 : crc << 1);
      }
      t[i] = crc;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  const auto& table = crc_table();
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ table[((crc >> 8) ^ data[i]) & 0xFF]);
  }
  return crc;
}

std::vector<std::uint8_t> encode_packet(std::uint8_t id, Instruction instruction, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> packet(header.begin(), header.end());
  packet.push_back(id);
  packet.push_back(0);  // length, filled in below
  packet.push_back(0);
  const std::size_t start = packet.size();
  packet.push_back(static_cast<std::uint8_t>(instruction));
  for (const std::uint8_t byte : body) {
    packet.push_back(byte);
    const std::size_t n = packet.size();
    if (n - start >= 3 && packet[n - 3] == 0xFF && packet[n - 2] == 0xFF && packet[n - 1] == 0xFD) {
      packet.push_back(0xFD);
    }
  }
  const std::size_t length = packet.size() - start + 2;
  packet[5] = static_cast<std::uint8_t>(length & 0xFF);
  packet[6] = static_cast<std::uint8_t>(length >> 8);
  const std::uint16_t crc = crc16(packet.data(), packet.size());
  packet.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  packet.push_back(static_cast<std::uint8_t>(crc >> 8));
  return packet;
}

std::string error_text(int error_number) {
  switch (error_number) {
    case 0: return "no error";
    case 1: return "result fail";
    case 2: return "instruction error";
    case 3: return "CRC error";
    case 4: return "data range error";
    case 5: return "data length error";
    case 6: return "data limit error";
    case 7: return "access error";
    default: return "unknown error " + std::to_string(error_number);
  }
}

bool to_status(const Packet& packet, StatusPacket& status) {
  if (packet.instruction != static_cast<std::uint8_t>(Instruction::status) || packet.body.empty()) return false;
  status.id = packet.id;
  status.error = packet.body[0];
  status.parameters.assign(packet.body.begin() + 1, packet.body.end());
  return true;
}

PacketParser::Result PacketParser::next(Packet& packet) {
  // Drop everything before the first header (or a header's possible beginning at the end).
  std::size_t start = 0;
  while (start + header.size() <= buffer_.size() &&
         !std::equal(header.begin(), header.end(), buffer_.begin() + static_cast<std::ptrdiff_t>(start))) {
    ++start;
  }
  if (start + header.size() > buffer_.size()) {
    // Keep a tail that may be the start of a header.
    std::size_t keep = 0;
    for (std::size_t k = std::min<std::size_t>(3, buffer_.size()); k > 0; --k) {
      if (std::equal(buffer_.end() - static_cast<std::ptrdiff_t>(k), buffer_.end(), header.begin())) {
        keep = k;
        break;
      }
    }
    buffer_.erase(buffer_.begin(), buffer_.end() - static_cast<std::ptrdiff_t>(keep));
    return Result::incomplete;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
  if (buffer_.size() < 7) return Result::incomplete;
  const std::size_t length = std::size_t(buffer_[5]) | (std::size_t(buffer_[6]) << 8);
  // At least the instruction and the CRC; the longest packet here is far below 1 kB.
  if (length < 3 || length > 1024) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + 4);
    return Result::malformed;
  }
  if (buffer_.size() < 7 + length) return Result::incomplete;
  const std::size_t total = 7 + length;
  const std::uint16_t expected = crc16(buffer_.data(), total - 2);
  const std::uint16_t received = static_cast<std::uint16_t>(buffer_[total - 2] | (buffer_[total - 1] << 8));
  if (expected != received) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + 4);
    return Result::crc_error;
  }
  packet.id = buffer_[4];
  packet.instruction = buffer_[7];
  packet.body.clear();
  for (std::size_t i = 8; i < total - 2; ++i) {
    // A stuffed FD follows FF FF FD (counted from the instruction byte on): drop it.
    if (buffer_[i] == 0xFD && i >= 10 && buffer_[i - 1] == 0xFD && buffer_[i - 2] == 0xFF && buffer_[i - 3] == 0xFF) {
      continue;
    }
    packet.body.push_back(buffer_[i]);
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
  return Result::packet;
}

std::vector<std::uint8_t> little_endian(std::uint32_t value, int bytes) {
  std::vector<std::uint8_t> out;
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF));
  return out;
}

std::uint32_t from_little_endian(const std::uint8_t* data, int bytes) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value |= std::uint32_t(data[i]) << (8 * i);
  return value;
}

}  // namespace activesense::dynamixel
