#pragma once
/// \file
/// The byte stream beneath the serial device protocols (the PTU's ASCII commands, Dynamixel
/// packets): a real port (SerialPort) or, in tests, a script of the device's side. The protocol
/// code sees only this interface, so every reply and error path can be tested without hardware.

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "activesense/hw/status.hpp"

namespace activesense::serial {

/// A bidirectional byte stream with timeouts. Calls return a hw::DeviceStatus: `timeout` when
/// nothing arrived or could be sent in time, `fault` when the connection broke (the transport is
/// then closed; open() reconnects). Not thread-safe.
class ByteTransport {
 public:
  ByteTransport() = default;
  ByteTransport(const ByteTransport&) = delete;
  ByteTransport& operator=(const ByteTransport&) = delete;
  virtual ~ByteTransport() = default;

  /// Opens (or re-opens after a fault) the connection; ok when it is open.
  virtual hw::DeviceStatus open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;

  /// Sends all `size` bytes, or returns timeout / fault.
  virtual hw::DeviceStatus write(const std::uint8_t* data, std::size_t size, std::chrono::nanoseconds timeout) = 0;

  /// Waits up to `timeout` for at least one byte, then returns what is there (at most
  /// `capacity` bytes) in `received`.
  virtual hw::DeviceStatus read_some(std::uint8_t* buffer, std::size_t capacity, std::size_t& received,
                                     std::chrono::nanoseconds timeout) = 0;

  /// Drops whatever arrived and was not read (stale replies after a timeout).
  virtual void discard_input() = 0;
};

}  // namespace activesense::serial
