#pragma once
// A pseudo-terminal pair whose master side a simulated device serves from a thread, so that the
// adapters' real termios code path (serial::SerialPort on the slave's path) is what is tested.

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace activesense::test {

class PseudoTerminal {
 public:
  /// `device` gets the bytes the adapter wrote and returns the device's answer (possibly empty).
  explicit PseudoTerminal(std::function<std::vector<std::uint8_t>(const std::vector<std::uint8_t>&)> device)
      : device_(std::move(device)) {
    char name[256] = {};
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    path_ = name;
    termios raw{};
    ::tcgetattr(slave_, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(slave_, TCSANOW, &raw);
    thread_ = std::thread([this] { serve(); });
  }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  ~PseudoTerminal() {
    hang_up();
    ::close(slave_);
  }

  /// The slave's path, e.g. /dev/pts/7: what the adapter opens.
  const std::string& path() const { return path_; }

  /// The device is unplugged: its side closes, and the adapter's reads and writes on the slave
  /// fail from then on (EIO), as a USB serial adapter's do when it is pulled out.
  void hang_up() {
    if (stop_.exchange(true)) return;
    thread_.join();
    ::close(master_);
    master_ = -1;
  }

 private:
  void serve() {
    std::vector<std::uint8_t> buffer(4096);
    while (!stop_) {
      pollfd waiting{master_, POLLIN, 0};
      if (::poll(&waiting, 1, 10) <= 0 || (waiting.revents & POLLIN) == 0) continue;
      const ssize_t n = ::read(master_, buffer.data(), buffer.size());
      if (n <= 0) continue;
      const std::vector<std::uint8_t> answer = device_({buffer.begin(), buffer.begin() + n});
      std::size_t sent = 0;
      while (sent < answer.size()) {
        const ssize_t w = ::write(master_, answer.data() + sent, answer.size() - sent);
        if (w <= 0) break;
        sent += static_cast<std::size_t>(w);
      }
    }
  }

  std::function<std::vector<std::uint8_t>(const std::vector<std::uint8_t>&)> device_;
  int master_ = -1, slave_ = -1;
  std::string path_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace activesense::test
