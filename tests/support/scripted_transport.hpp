#pragma once
// A serial::ByteTransport that plays the device's side from a script: each expected write is
// answered by scripted bytes (delivered in chunks of `chunk` bytes, to exercise partial reads),
// or by silence. Reads with nothing left return timeout at once, so timeout paths cost no time.
// Faults can be injected on the next write or read.

#include <algorithm>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "activesense/serial/byte_transport.hpp"

namespace activesense::test {

class ScriptedTransport final : public serial::ByteTransport {
 public:
  using Bytes = std::vector<std::uint8_t>;

  static Bytes bytes(const std::string& text) { return Bytes(text.begin(), text.end()); }

  /// After a write of `expected`, the device answers `reply` (empty: says nothing).
  void expect(Bytes expected, Bytes reply) { script_.push_back({std::move(expected), std::move(reply)}); }
  void expect(const std::string& expected, const std::string& reply) { expect(bytes(expected), bytes(reply)); }
  /// Bytes the device sends unasked, readable now.
  void inject(const Bytes& data) { readable_.insert(readable_.end(), data.begin(), data.end()); }

  hw::DeviceStatus open() override {
    ++opens;
    if (refuse_open) return hw::DeviceStatus::fault;
    open_ = true;
    return hw::DeviceStatus::ok;
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }

  hw::DeviceStatus write(const std::uint8_t* data, std::size_t size, std::chrono::nanoseconds) override {
    if (!open_) return hw::DeviceStatus::fault;
    if (fail_next_write) {
      fail_next_write = false;
      open_ = false;
      return hw::DeviceStatus::fault;
    }
    const Bytes sent(data, data + size);
    writes.push_back(sent);
    if (script_.empty()) {
      unexpected.push_back(sent);
      return hw::DeviceStatus::ok;
    }
    const Step step = script_.front();
    script_.pop_front();
    if (step.expected != sent) unexpected.push_back(sent);
    readable_.insert(readable_.end(), step.reply.begin(), step.reply.end());
    return hw::DeviceStatus::ok;
  }

  hw::DeviceStatus read_some(std::uint8_t* buffer, std::size_t capacity, std::size_t& received,
                             std::chrono::nanoseconds) override {
    received = 0;
    if (!open_) return hw::DeviceStatus::fault;
    if (fail_next_read) {
      fail_next_read = false;
      open_ = false;
      return hw::DeviceStatus::fault;
    }
    if (readable_.empty()) return hw::DeviceStatus::timeout;
    received = std::min({capacity, chunk, readable_.size()});
    std::copy(readable_.begin(), readable_.begin() + static_cast<std::ptrdiff_t>(received), buffer);
    readable_.erase(readable_.begin(), readable_.begin() + static_cast<std::ptrdiff_t>(received));
    return hw::DeviceStatus::ok;
  }

  void discard_input() override {
    ++discards;
    readable_.clear();
  }

  bool script_done() const { return script_.empty(); }
  std::string written_text() const {
    std::string text;
    for (const Bytes& w : writes) text.append(w.begin(), w.end());
    return text;
  }

  std::size_t chunk = 1000;
  bool fail_next_write = false, fail_next_read = false, refuse_open = false;
  int opens = 0, discards = 0;
  std::vector<Bytes> writes, unexpected;

 private:
  struct Step {
    Bytes expected, reply;
  };
  std::deque<Step> script_;
  std::deque<std::uint8_t> readable_;
  bool open_ = false;
};

}  // namespace activesense::test
