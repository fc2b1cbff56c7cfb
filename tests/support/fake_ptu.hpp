#pragma once
// The device side of a FLIR PTU in terse mode, echo off, for end-to-end tests: it keeps
// positions, speeds and limits, moves its axes at the commanded speed in real time, answers
// "A" when the motion is over, and refuses goals beyond its limits as the unit does.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace activesense::test {

class FakePtu {
 public:
  /// What a PTU on a noisy line answers: bytes that are no reply (a NUL-free mix of text and
  /// 0xff, with line ends).
  static std::vector<std::uint8_t> noise_reply() { return {'x', 0xff, '\n', '?', '9', '9', 'e', '9', '9', '\r', '\n'}; }

  struct Axis {
    double resolution_arcsec;
    long min, max;
    long speed = 1000;
    long goal = 0;
    double from = 0;  // position when the goal was set
    std::chrono::steady_clock::time_point since = std::chrono::steady_clock::now();

    double at(std::chrono::steady_clock::time_point now) const {
      const double travelled = double(speed) * std::chrono::duration<double>(now - since).count();
      const double distance = double(goal) - from;
      return std::fabs(distance) <= travelled ? double(goal) : from + std::copysign(travelled, distance);
    }
  };

  /// Bytes from the adapter in, the unit's replies out.
  std::vector<std::uint8_t> operator()(const std::vector<std::uint8_t>& input) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (const std::uint8_t byte : input) {
      const char c = static_cast<char>(byte);
      if (c == ' ' || c == '\r' || c == '\n') {
        if (!token_.empty()) out += execute(token_);
        token_.clear();
      } else {
        token_ += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      }
    }
    return {out.begin(), out.end()};
  }

  std::vector<std::string> commands() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }

  Axis pan{185.1428, -3090, 3090};
  Axis tilt{46.2857, -3630, 2410};

 private:
  std::string execute(const std::string& command) {
    commands_.push_back(command);
    const auto now = std::chrono::steady_clock::now();
    if (command == "FT" || command == "ED" || command == "CI" || command == "LE" || command == "H") return "*\r\n";
    if (command == "R") return "!T!T!P!P*\r\n";
    if (command == "A") {
      for (Axis* axis : {&pan, &tilt}) {
        const double remaining = std::fabs(double(axis->goal) - axis->at(now)) / double(axis->speed);
        std::this_thread::sleep_for(std::chrono::duration<double>(remaining));
      }
      return "*\r\n";
    }
    if (command.size() < 2 || (command[0] != 'P' && command[0] != 'T')) return "! Illegal command\r\n";
    Axis& axis = command[0] == 'P' ? pan : tilt;
    const char what = command[1];
    const std::string number = command.substr(2);
    if (number.empty()) {
      switch (what) {
        case 'R': return "* " + std::to_string(axis.resolution_arcsec) + "\r\n";
        case 'N': return "* " + std::to_string(axis.min) + "\r\n";
        case 'X': return "* " + std::to_string(axis.max) + "\r\n";
        case 'L': return "* 0\r\n";
        case 'U': return "* 6000\r\n";
        case 'P': return "* " + std::to_string(std::lround(axis.at(now))) + "\r\n";
        case 'S': return "* " + std::to_string(axis.speed) + "\r\n";
        default: return "! Illegal command\r\n";
      }
    }
    char* end = nullptr;
    const long value = std::strtol(number.c_str(), &end, 10);
    if (*end != '\0') return "! Illegal command argument\r\n";
    if (what == 'P') {
      if (value < axis.min || value > axis.max) return "! Maximum allowable position exceeded\r\n";
      axis.from = axis.at(now);
      axis.since = now;
      axis.goal = value;
      return "*\r\n";
    }
    if (what == 'S') {
      if (value <= 0 || value > 6000) return "! Maximum allowable speed exceeded\r\n";
      axis.from = axis.at(now);
      axis.since = now;
      axis.speed = value;
      return "*\r\n";
    }
    return "! Illegal command\r\n";
  }

  mutable std::mutex mutex_;
  std::string token_;
  std::vector<std::string> commands_;
};

}  // namespace activesense::test
