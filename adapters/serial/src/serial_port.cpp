#include "activesense/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace activesense::serial {
namespace {

bool speed_constant(int baud_rate, speed_t& speed) {
  switch (baud_rate) {
    case 1200: speed = B1200; return true;
    case 2400: speed = B2400; return true;
    case 4800: speed = B4800; return true;
    case 9600: speed = B9600; return true;
    case 19200: speed = B19200; return true;
    case 38400: speed = B38400; return true;
    case 57600: speed = B57600; return true;
    case 115200: speed = B115200; return true;
    case 230400: speed = B230400; return true;
    case 460800: speed = B460800; return true;
    case 500000: speed = B500000; return true;
    case 921600: speed = B921600; return true;
    case 1000000: speed = B1000000; return true;
    case 2000000: speed = B2000000; return true;
    case 3000000: speed = B3000000; return true;
    case 4000000: speed = B4000000; return true;
    default: return false;
  }
}

int poll_timeout_ms(std::chrono::nanoseconds remaining) {
  if (remaining <= std::chrono::nanoseconds(0)) return 0;
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(remaining).count();
  return ms > 1000000 ? 1000000 : static_cast<int>(ms);
}

}  // namespace

bool supported_baud_rate(int baud_rate) {
  speed_t speed;
  return speed_constant(baud_rate, speed);
}

hw::DeviceStatus SerialPort::fail(const std::string& what) {
  last_error_ = settings_.path + ": " + what;
  close();
  return hw::DeviceStatus::fault;
}

hw::DeviceStatus SerialPort::open() {
  if (is_open()) return hw::DeviceStatus::ok;
  speed_t speed;
  if (!speed_constant(settings_.baud_rate, speed)) {
    last_error_ = settings_.path + ": baud rate " + std::to_string(settings_.baud_rate) + " is not supported";
    return hw::DeviceStatus::fault;
  }
  fd_ = ::open(settings_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
  termios options{};
  if (::tcgetattr(fd_, &options) != 0) return fail(std::string("not a serial port: ") + std::strerror(errno));
  ::cfmakeraw(&options);
  options.c_cflag |= CLOCAL | CREAD;
  options.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  options.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  options.c_cc[VMIN] = 0;
  options.c_cc[VTIME] = 0;
  if (::cfsetispeed(&options, speed) != 0 || ::cfsetospeed(&options, speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &options) != 0) {
    return fail(std::string("cannot configure: ") + std::strerror(errno));
  }
  ::tcflush(fd_, TCIOFLUSH);
  last_error_.clear();
  return hw::DeviceStatus::ok;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

hw::DeviceStatus SerialPort::write(const std::uint8_t* data, std::size_t size, std::chrono::nanoseconds timeout) {
  if (!is_open()) return hw::DeviceStatus::fault;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t sent = 0;
  while (sent < size) {
    const ssize_t n = ::write(fd_, data + sent, size - sent);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      return fail(std::string("write failed: ") + std::strerror(errno));
    }
    pollfd waiting{fd_, POLLOUT, 0};
    const int ready = ::poll(&waiting, 1, poll_timeout_ms(deadline - std::chrono::steady_clock::now()));
    if (ready == 0) return hw::DeviceStatus::timeout;
    if (ready < 0 && errno != EINTR) return fail(std::string("poll failed: ") + std::strerror(errno));
    if (ready > 0 && (waiting.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) return fail("the port hung up");
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus SerialPort::read_some(std::uint8_t* buffer, std::size_t capacity, std::size_t& received,
                                       std::chrono::nanoseconds timeout) {
  received = 0;
  if (!is_open()) return hw::DeviceStatus::fault;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, capacity);
    if (n > 0) {
      received = static_cast<std::size_t>(n);
      return hw::DeviceStatus::ok;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      return fail(std::string("read failed: ") + std::strerror(errno));
    }
    const auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::nanoseconds(0)) return hw::DeviceStatus::timeout;
    pollfd waiting{fd_, POLLIN, 0};
    const int ready = ::poll(&waiting, 1, poll_timeout_ms(remaining));
    if (ready == 0) return hw::DeviceStatus::timeout;
    if (ready < 0 && errno != EINTR) return fail(std::string("poll failed: ") + std::strerror(errno));
    if (ready > 0 && (waiting.revents & POLLIN) == 0 && (waiting.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      return fail("the port hung up");
    }
  }
}

void SerialPort::discard_input() {
  if (is_open()) ::tcflush(fd_, TCIFLUSH);
}

}  // namespace activesense::serial
