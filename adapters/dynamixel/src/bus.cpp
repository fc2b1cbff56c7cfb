#include "activesense/dynamixel/bus.hpp"

namespace activesense::dynamixel {
namespace {

// The parameters that start with a 16-bit address (and a 16-bit length, for reads), then `rest`.
std::vector<std::uint8_t> parameters_at(std::uint16_t address, const std::uint16_t* length,
                                        const std::vector<std::uint8_t>& rest) {
  std::vector<std::uint8_t> parameters;
  parameters.reserve(4 + rest.size());
  parameters.push_back(static_cast<std::uint8_t>(address & 0xFF));
  parameters.push_back(static_cast<std::uint8_t>(address >> 8));
  if (length) {
    parameters.push_back(static_cast<std::uint8_t>(*length & 0xFF));
    parameters.push_back(static_cast<std::uint8_t>(*length >> 8));
  }
  for (const std::uint8_t byte : rest) parameters.push_back(byte);
  return parameters;
}

}  // namespace

hw::DeviceStatus DynamixelBus::open() {
  const hw::DeviceStatus status = transport_.open();
  if (status != hw::DeviceStatus::ok) {
    last_error_ = "cannot open the serial port";
    return status;
  }
  transport_.discard_input();
  parser_.clear();
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus DynamixelBus::send(std::uint8_t id, Instruction instruction,
                                    const std::vector<std::uint8_t>& parameters) {
  if (!transport_.is_open()) {
    last_error_ = "the serial port is not open";
    return hw::DeviceStatus::fault;
  }
  // Whatever is left from an earlier, timed-out exchange would be taken for this reply.
  transport_.discard_input();
  parser_.clear();
  const std::vector<std::uint8_t> packet = encode_packet(id, instruction, parameters);
  const hw::DeviceStatus status = transport_.write(packet.data(), packet.size(), reply_timeout_);
  if (status != hw::DeviceStatus::ok) last_error_ = std::string("cannot send to the bus: ") + hw::to_string(status);
  return status;
}

hw::DeviceStatus DynamixelBus::receive(std::uint8_t id, StatusPacket& packet,
                                       std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    Packet received_packet;
    switch (parser_.next(received_packet)) {
      case PacketParser::Result::packet:
        if (received_packet.id != id) continue;  // another servo's late reply
        if (!to_status(received_packet, packet)) {
          last_error_ = "servo " + std::to_string(id) + ": a packet that is not a status packet";
          return hw::DeviceStatus::invalid_reading;
        }
        alert_ = packet.alert();
        if (packet.error_number() != 0) {
          last_error_ = "servo " + std::to_string(id) + ": " + error_text(packet.error_number());
          return hw::DeviceStatus::fault;
        }
        return hw::DeviceStatus::ok;
      case PacketParser::Result::crc_error:
        last_error_ = "servo " + std::to_string(id) + ": status packet with a wrong CRC";
        return hw::DeviceStatus::invalid_reading;
      case PacketParser::Result::malformed:
        last_error_ = "servo " + std::to_string(id) + ": malformed status packet";
        return hw::DeviceStatus::invalid_reading;
      case PacketParser::Result::incomplete: break;
    }
    std::uint8_t buffer[256];
    std::size_t received = 0;
    const auto now = std::chrono::steady_clock::now();
    const hw::DeviceStatus status = transport_.read_some(buffer, sizeof buffer, received,
                                                         deadline > now ? deadline - now : std::chrono::nanoseconds(0));
    if (status == hw::DeviceStatus::timeout) {
      last_error_ = "servo " + std::to_string(id) + " did not answer in time";
      return status;
    }
    if (status != hw::DeviceStatus::ok) {
      last_error_ = "reading from the bus failed";
      return status;
    }
    parser_.feed(buffer, received);
  }
}

hw::DeviceStatus DynamixelBus::ping(std::uint8_t id, PingReply& reply) {
  hw::DeviceStatus status = send(id, Instruction::ping, {});
  if (status != hw::DeviceStatus::ok) return status;
  StatusPacket packet;
  status = receive(id, packet, std::chrono::steady_clock::now() + reply_timeout_);
  if (status != hw::DeviceStatus::ok) return status;
  if (packet.parameters.size() != 3) {
    last_error_ = "servo " + std::to_string(id) + ": ping reply of " + std::to_string(packet.parameters.size()) +
                  " bytes, expected 3";
    return hw::DeviceStatus::invalid_reading;
  }
  reply.model_number = static_cast<std::uint16_t>(from_little_endian(packet.parameters.data(), 2));
  reply.firmware_version = packet.parameters[2];
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus DynamixelBus::read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                                    std::vector<std::uint8_t>& data) {
  hw::DeviceStatus status = send(id, Instruction::read, parameters_at(address, &length, {}));
  if (status != hw::DeviceStatus::ok) return status;
  StatusPacket packet;
  status = receive(id, packet, std::chrono::steady_clock::now() + reply_timeout_);
  if (status != hw::DeviceStatus::ok) return status;
  if (packet.parameters.size() != length) {
    last_error_ = "servo " + std::to_string(id) + ": read " + std::to_string(packet.parameters.size()) +
                  " bytes, expected " + std::to_string(length);
    return hw::DeviceStatus::invalid_reading;
  }
  data = std::move(packet.parameters);
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus DynamixelBus::write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data) {
  hw::DeviceStatus status = send(id, Instruction::write, parameters_at(address, nullptr, data));
  if (status != hw::DeviceStatus::ok || id == broadcast_id) return status;
  StatusPacket packet;
  return receive(id, packet, std::chrono::steady_clock::now() + reply_timeout_);
}

hw::DeviceStatus DynamixelBus::sync_read(std::uint16_t address, std::uint16_t length,
                                         const std::vector<std::uint8_t>& ids,
                                         std::vector<std::vector<std::uint8_t>>& data) {
  hw::DeviceStatus status = send(broadcast_id, Instruction::sync_read, parameters_at(address, &length, ids));
  if (status != hw::DeviceStatus::ok) return status;
  data.assign(ids.size(), {});
  const auto deadline = std::chrono::steady_clock::now() + reply_timeout_;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    StatusPacket packet;
    status = receive(ids[i], packet, deadline);
    if (status != hw::DeviceStatus::ok) return status;
    if (packet.parameters.size() != length) {
      last_error_ = "servo " + std::to_string(ids[i]) + ": sync read of " + std::to_string(packet.parameters.size()) +
                    " bytes, expected " + std::to_string(length);
      return hw::DeviceStatus::invalid_reading;
    }
    data[i] = std::move(packet.parameters);
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus DynamixelBus::sync_write(std::uint16_t address, std::uint16_t length,
                                          const std::vector<std::uint8_t>& ids,
                                          const std::vector<std::vector<std::uint8_t>>& data) {
  if (ids.size() != data.size()) {
    last_error_ = "sync write: one data block per servo";
    return hw::DeviceStatus::invalid_argument;
  }
  std::vector<std::uint8_t> blocks;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (data[i].size() != length) {
      last_error_ = "sync write: servo " + std::to_string(ids[i]) + "'s data is not " + std::to_string(length) + " bytes";
      return hw::DeviceStatus::invalid_argument;
    }
    blocks.push_back(ids[i]);
    for (const std::uint8_t byte : data[i]) blocks.push_back(byte);
  }
  return send(broadcast_id, Instruction::sync_write, parameters_at(address, &length, blocks));
}

hw::DeviceStatus DynamixelBus::read_value(std::uint8_t id, std::uint16_t address, int bytes, std::uint32_t& value) {
  if (bytes != 1 && bytes != 2 && bytes != 4) return hw::DeviceStatus::invalid_argument;
  std::vector<std::uint8_t> data;
  const hw::DeviceStatus status = read(id, address, static_cast<std::uint16_t>(bytes), data);
  if (status == hw::DeviceStatus::ok) value = from_little_endian(data.data(), bytes);
  return status;
}

hw::DeviceStatus DynamixelBus::write_value(std::uint8_t id, std::uint16_t address, int bytes, std::uint32_t value) {
  if (bytes != 1 && bytes != 2 && bytes != 4) return hw::DeviceStatus::invalid_argument;
  return write(id, address, little_endian(value, bytes));
}

}  // namespace activesense::dynamixel
