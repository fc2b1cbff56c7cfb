#pragma once
/// \file
/// A POSIX serial port (termios): raw 8N1 at a given baud rate, no flow control, timeouts by
/// poll(). Serves the PTU and Dynamixel adapters on USB-serial adapters (/dev/ttyUSB*,
/// /dev/ttyACM*) and, in tests, on pseudo-terminals.

#include <string>

#include "activesense/serial/byte_transport.hpp"

namespace activesense::serial {

/// The port's settings.
struct SerialSettings {
  std::string path;        ///< e.g. /dev/ttyUSB0
  int baud_rate = 9600;    ///< one of the standard termios rates, 1200 .. 4000000
};

/// Whether termios has a speed constant for `baud_rate`.
bool supported_baud_rate(int baud_rate);

/// A serial port. open() fails with `fault` (and says why in last_error()) when the path does not
/// exist, is not a terminal, or the rate is not supported; a read or write that finds the port
/// gone (EIO, hang-up) closes it and returns `fault`.
class SerialPort final : public ByteTransport {
 public:
  explicit SerialPort(SerialSettings settings) : settings_(std::move(settings)) {}
  ~SerialPort() override { close(); }

  hw::DeviceStatus open() override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  hw::DeviceStatus write(const std::uint8_t* data, std::size_t size, std::chrono::nanoseconds timeout) override;
  hw::DeviceStatus read_some(std::uint8_t* buffer, std::size_t capacity, std::size_t& received,
                             std::chrono::nanoseconds timeout) override;
  void discard_input() override;

  const SerialSettings& settings() const { return settings_; }
  /// What went wrong last (empty when nothing did).
  const std::string& last_error() const { return last_error_; }

 private:
  hw::DeviceStatus fail(const std::string& what);

  SerialSettings settings_;
  int fd_ = -1;
  std::string last_error_;
};

}  // namespace activesense::serial
