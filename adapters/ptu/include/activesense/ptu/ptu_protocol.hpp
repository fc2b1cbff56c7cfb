#pragma once
/// \file
/// The FLIR (Directed Perception) pan-tilt unit's ASCII command protocol (PTU-D46/D48/E46
/// command reference), in terse mode with echo off: a command is letters and an optional signed
/// number ended by a space ("TP-500 "); the unit answers "*" and an optional value, then CR LF,
/// on success, "!" and a message on error. Limit hits while moving arrive unrequested as "!P" /
/// "!T" before the next reply. Positions are encoder steps; the unit reports its resolution in
/// arc seconds per step, which converts them to radians. The paper's head (section 2.1) uses the
/// tilt axis; pan is exposed too.

#include <array>
#include <chrono>
#include <string>

#include "activesense/serial/byte_transport.hpp"

namespace activesense::ptu {

/// One of the unit's two axes.
enum class PtuAxis { pan, tilt };

/// What the unit reports about one axis at initialisation.
struct PtuAxisInfo {
  double resolution_rad = 0.0;  ///< radians per encoder step (from "PR" / "TR", arc seconds)
  long min_position = 0;        ///< steps ("PN" / "TN")
  long max_position = 0;        ///< steps ("PX" / "TX")
  long min_speed = 0;           ///< steps/s ("PL" / "TL"), the lower speed limit
  long max_speed = 0;           ///< steps/s ("PU" / "TU"), the upper speed limit

  double min_rad() const { return double(min_position) * resolution_rad; }
  double max_rad() const { return double(max_position) * resolution_rad; }
};

/// How long to wait for the unit.
struct PtuTimeouts {
  std::chrono::milliseconds reply{500};    ///< any command's reply
  std::chrono::milliseconds reset{60000};  ///< "R": the unit calibrates both axes
};

/// A parsed reply line.
struct PtuReply {
  bool ok = false;     ///< "*" (true) or "!" (false)
  std::string value;   ///< what followed "*" or "!", trimmed
  int pan_limit_hits = 0, tilt_limit_hits = 0;  ///< "!P" / "!T" that preceded it
};

/// Parses one reply line (without CR LF). Returns false for a line that is neither a success
/// nor an error (garbage, an echo, a partial line).
bool parse_reply_line(const std::string& line, PtuReply& reply);

/// The protocol client. Commands block until the reply (or the timeout). Before each command,
/// whatever arrived unasked is read and dropped (a reply that came after its timeout must not
/// answer the next command), counting the limit hits in it. Not thread-safe.
class PtuProtocol {
 public:
  explicit PtuProtocol(serial::ByteTransport& transport, PtuTimeouts timeouts = {})
      : transport_(transport), timeouts_(timeouts) {}

  /// Opens the transport, selects terse feedback, echo off, immediate execution and enforced
  /// limits, and reads both axes' resolution, position and speed limits.
  hw::DeviceStatus initialize();

  /// Whether initialize() succeeded (and no reconnect is needed).
  bool initialized() const { return initialized_ && transport_.is_open(); }
  const PtuAxisInfo& axis(PtuAxis axis) const { return info_[index(axis)]; }

  /// Absolute position command in steps ("TP<n> "). Out of the unit's limits: invalid_argument,
  /// nothing sent.
  hw::DeviceStatus set_position(PtuAxis axis, long steps);
  hw::DeviceStatus position(PtuAxis axis, long& steps);
  /// Desired speed in steps/s ("TS<n> "); outside [min_speed, max_speed]: invalid_argument.
  hw::DeviceStatus set_speed(PtuAxis axis, long steps_per_s);
  hw::DeviceStatus speed(PtuAxis axis, long& steps_per_s);

  /// The same in radians (rounded to the nearest step) and rad/s.
  hw::DeviceStatus set_position_rad(PtuAxis axis, double rad);
  hw::DeviceStatus position_rad(PtuAxis axis, double& rad);
  hw::DeviceStatus set_speed_rad_s(PtuAxis axis, double rad_s);

  /// "A ": waits until both axes have stopped (up to `timeout`).
  hw::DeviceStatus await(std::chrono::nanoseconds timeout);
  /// "H ": stops both axes now.
  hw::DeviceStatus halt();
  /// "R ": recalibrates both axes (they travel to their limits and back).
  hw::DeviceStatus reset();

  /// Sends any command (without the trailing space) and returns its reply, for what this class
  /// does not wrap. Errors: fault with the unit's message in last_error().
  hw::DeviceStatus command(const std::string& text, PtuReply& reply, std::chrono::nanoseconds timeout);

  /// Limit hits ("!P", "!T") seen since construction.
  int limit_hits(PtuAxis axis) const { return limit_hits_[index(axis)]; }
  /// The unit's last error message, or what went wrong on the line.
  const std::string& last_error() const { return last_error_; }

 private:
  static std::size_t index(PtuAxis axis) { return axis == PtuAxis::pan ? 0 : 1; }
  static char letter(PtuAxis axis) { return axis == PtuAxis::pan ? 'P' : 'T'; }
  hw::DeviceStatus query_number(const std::string& text, double& value);
  /// "<axis><item><value> " after checking value in [min, max]; "<axis><item> " read back.
  hw::DeviceStatus set_item(PtuAxis axis, char item, long value, long min, long max, const char* what);
  hw::DeviceStatus query_item(PtuAxis axis, char item, long& value);
  hw::DeviceStatus read_line(std::string& line, std::chrono::steady_clock::time_point deadline);
  void drain_stale_input();

  serial::ByteTransport& transport_;
  PtuTimeouts timeouts_;
  std::array<PtuAxisInfo, 2> info_{};
  std::array<int, 2> limit_hits_{};
  std::string pending_;  ///< bytes received after the last complete line
  std::string last_error_;
  bool initialized_ = false;
};

}  // namespace activesense::ptu
