#include "activesense/ptu/ptu_protocol.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace activesense::ptu {
namespace {

constexpr double arcsec_to_rad = 3.14159265358979323846 / (180.0 * 3600.0);

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

bool starts_with_ignoring_case(const std::string& text, const std::string& prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(text[i])) != std::toupper(static_cast<unsigned char>(prefix[i]))) {
      return false;
    }
  }
  return true;
}

// A whole-string decimal number, or false.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(value);
}

// The most steps a position or speed may have in magnitude (a PTU's range is a few 10^4 steps;
// set_position_rad refuses more too).
constexpr double max_steps = 1e9;
// The coarsest resolution a unit may report: one step of a degree.
constexpr double max_resolution_arcsec = 3600.0;

// A count of steps: an integer of at most max_steps in magnitude.
bool is_steps(double value) { return value == std::floor(value) && std::fabs(value) <= max_steps; }

// Removes the unrequested limit hits that lead a line: "!P", "!T", possibly several ("!T!T!P!P*"
// after a reset), and counts them.
std::string strip_limit_hits(const std::string& raw, int& pan_hits, int& tilt_hits) {
  std::string line = trim(raw);
  while (line.size() >= 2 && line[0] == '!' && (line[1] == 'P' || line[1] == 'T')) {
    (line[1] == 'P' ? pan_hits : tilt_hits) += 1;
    line = trim(line.substr(2));
  }
  return line;
}

}  // namespace

bool parse_reply_line(const std::string& raw, PtuReply& reply) {
  reply = PtuReply{};
  const std::string line = strip_limit_hits(raw, reply.pan_limit_hits, reply.tilt_limit_hits);
  if (line.empty()) return false;
  if (line[0] == '*') {
    reply.ok = true;
  } else if (line[0] == '!') {
    reply.ok = false;
  } else {
    return false;
  }
  reply.value = trim(line.substr(1));
  return true;
}

hw::DeviceStatus PtuProtocol::read_line(std::string& line, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto newline = pending_.find('\n');
    if (newline != std::string::npos) {
      line = pending_.substr(0, newline);
      pending_.erase(0, newline + 1);
      return hw::DeviceStatus::ok;
    }
    if (pending_.size() > 4096) {
      last_error_ = "the unit sent more than 4096 bytes without a line end";
      pending_.clear();
      return hw::DeviceStatus::invalid_reading;
    }
    std::uint8_t buffer[256];
    std::size_t received = 0;
    const auto now = std::chrono::steady_clock::now();
    const hw::DeviceStatus status =
        transport_.read_some(buffer, sizeof buffer, received, deadline > now ? deadline - now : std::chrono::nanoseconds(0));
    if (status != hw::DeviceStatus::ok) return status;
    pending_.append(reinterpret_cast<const char*>(buffer), received);
  }
}

void PtuProtocol::drain_stale_input() {
  // What arrived since the last reply: the rest of a reply that came too late, or limit hits.
  std::string stale = pending_;
  pending_.clear();
  std::uint8_t buffer[256];
  std::size_t received = 0;
  while (transport_.read_some(buffer, sizeof buffer, received, std::chrono::nanoseconds(0)) == hw::DeviceStatus::ok &&
         received > 0) {
    stale.append(reinterpret_cast<const char*>(buffer), received);
  }
  for (std::size_t at = stale.find('!'); at != std::string::npos && at + 1 < stale.size(); at = stale.find('!', at + 1)) {
    if (stale[at + 1] == 'P') ++limit_hits_[0];
    if (stale[at + 1] == 'T') ++limit_hits_[1];
  }
}

hw::DeviceStatus PtuProtocol::command(const std::string& text, PtuReply& reply, std::chrono::nanoseconds timeout) {
  if (!transport_.is_open()) {
    last_error_ = "the serial port is not open";
    return hw::DeviceStatus::fault;
  }
  drain_stale_input();
  const std::string wire = text + " ";
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  hw::DeviceStatus status =
      transport_.write(reinterpret_cast<const std::uint8_t*>(wire.data()), wire.size(), timeout);
  if (status != hw::DeviceStatus::ok) {
    last_error_ = "cannot send '" + text + "': " + hw::to_string(status);
    return status;
  }
  int pan_hits = 0, tilt_hits = 0;
  for (;;) {
    std::string line;
    status = read_line(line, deadline);
    if (status == hw::DeviceStatus::timeout) {
      last_error_ = "no reply to '" + text + "' in time";
      transport_.discard_input();
      pending_.clear();
      return status;
    }
    if (status != hw::DeviceStatus::ok) {
      if (last_error_.empty() || status == hw::DeviceStatus::fault) last_error_ = "reading the reply to '" + text + "' failed";
      return status;
    }
    std::string body = trim(line);
    if (body.empty()) continue;
    // With echo still on (before "ED" took effect) the unit repeats the command first.
    if (starts_with_ignoring_case(body, text) && body.size() > text.size() &&
        (body[text.size()] == ' ' || body[text.size()] == '*' || body[text.size()] == '!')) {
      body = trim(body.substr(text.size()));
    }
    // A line of nothing but limit hits ("!T") is an unrequested report: count it, read on.
    body = strip_limit_hits(body, pan_hits, tilt_hits);
    if (body.empty()) continue;
    if (!parse_reply_line(body, reply)) {
      last_error_ = "unexpected reply '" + body + "' to '" + text + "'";
      transport_.discard_input();
      pending_.clear();
      return hw::DeviceStatus::invalid_reading;
    }
    reply.pan_limit_hits += pan_hits;
    reply.tilt_limit_hits += tilt_hits;
    limit_hits_[0] += reply.pan_limit_hits;
    limit_hits_[1] += reply.tilt_limit_hits;
    if (!reply.ok) {
      last_error_ = "the unit refused '" + text + "': " + reply.value;
      return hw::DeviceStatus::fault;
    }
    return hw::DeviceStatus::ok;
  }
}

hw::DeviceStatus PtuProtocol::query_number(const std::string& text, double& value) {
  PtuReply reply;
  const hw::DeviceStatus status = command(text, reply, timeouts_.reply);
  if (status != hw::DeviceStatus::ok) return status;
  if (!parse_number(reply.value, value)) {
    last_error_ = "the reply '" + reply.value + "' to '" + text + "' is not a number";
    return hw::DeviceStatus::invalid_reading;
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus PtuProtocol::initialize() {
  initialized_ = false;
  last_error_.clear();
  hw::DeviceStatus status = transport_.open();
  if (status != hw::DeviceStatus::ok) {
    last_error_ = "cannot open the serial port";
    return status;
  }
  transport_.discard_input();
  pending_.clear();
  PtuReply reply;
  for (const char* setup : {"FT", "ED", "CI", "LE"}) {
    status = command(setup, reply, timeouts_.reply);
    if (status != hw::DeviceStatus::ok) return status;
  }
  for (const PtuAxis axis : {PtuAxis::pan, PtuAxis::tilt}) {
    const std::string a(1, letter(axis));
    double resolution_arcsec = 0, min_position = 0, max_position = 0, min_speed = 0, max_speed = 0;
    for (auto [query, value] : {std::pair{a + "R", &resolution_arcsec}, std::pair{a + "N", &min_position},
                                std::pair{a + "X", &max_position}, std::pair{a + "L", &min_speed},
                                std::pair{a + "U", &max_speed}}) {
      status = query_number(query, *value);
      if (status != hw::DeviceStatus::ok) return status;
    }
    if (!(resolution_arcsec > 0) || resolution_arcsec > max_resolution_arcsec || !is_steps(min_position) ||
        !is_steps(max_position) || !is_steps(min_speed) || !is_steps(max_speed) || !(min_position < max_position) ||
        !(min_speed >= 0) || !(min_speed <= max_speed)) {
      last_error_ = std::string("the unit reported an impossible ") + (axis == PtuAxis::pan ? "pan" : "tilt") +
                    " axis (resolution outside (0, 3600] arcsec, or position or speed limits not integers of at "
                    "most 1e9 steps in order)";
      return hw::DeviceStatus::invalid_reading;
    }
    PtuAxisInfo& info = info_[index(axis)];
    info.resolution_rad = resolution_arcsec * arcsec_to_rad;
    info.min_position = long(min_position);
    info.max_position = long(max_position);
    info.min_speed = long(min_speed);
    info.max_speed = long(max_speed);
  }
  initialized_ = true;
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus PtuProtocol::set_item(PtuAxis axis, char item, long value, long min, long max, const char* what) {
  if (!initialized()) return hw::DeviceStatus::not_active;
  if (value < min || value > max) {
    last_error_ = std::string(what) + " " + std::to_string(value) + " is outside the unit's limits [" +
                  std::to_string(min) + ", " + std::to_string(max) + "]";
    return hw::DeviceStatus::invalid_argument;
  }
  PtuReply reply;
  return command(std::string{letter(axis), item} + std::to_string(value), reply, timeouts_.reply);
}

hw::DeviceStatus PtuProtocol::query_item(PtuAxis axis, char item, long& value) {
  if (!initialized()) return hw::DeviceStatus::not_active;
  double number = 0;
  const std::string query{letter(axis), item};
  const hw::DeviceStatus status = query_number(query, number);
  if (status != hw::DeviceStatus::ok) return status;
  if (!is_steps(number)) {
    last_error_ = "the reply to '" + query + "' is not an integer of at most 1e9 steps";
    return hw::DeviceStatus::invalid_reading;
  }
  value = long(number);
  return status;
}

hw::DeviceStatus PtuProtocol::set_position(PtuAxis axis, long steps) {
  const PtuAxisInfo& info = info_[index(axis)];
  return set_item(axis, 'P', steps, info.min_position, info.max_position, "position");
}

hw::DeviceStatus PtuProtocol::position(PtuAxis axis, long& steps) { return query_item(axis, 'P', steps); }

hw::DeviceStatus PtuProtocol::set_speed(PtuAxis axis, long steps_per_s) {
  const PtuAxisInfo& info = info_[index(axis)];
  return set_item(axis, 'S', steps_per_s, info.min_speed, info.max_speed, "speed");
}

hw::DeviceStatus PtuProtocol::speed(PtuAxis axis, long& steps_per_s) { return query_item(axis, 'S', steps_per_s); }

hw::DeviceStatus PtuProtocol::set_position_rad(PtuAxis axis, double rad) {
  if (!initialized()) return hw::DeviceStatus::not_active;
  if (!std::isfinite(rad)) return hw::DeviceStatus::invalid_argument;
  const double steps = rad / info_[index(axis)].resolution_rad;
  if (std::fabs(steps) > max_steps) return hw::DeviceStatus::invalid_argument;
  return set_position(axis, std::lround(steps));
}

hw::DeviceStatus PtuProtocol::position_rad(PtuAxis axis, double& rad) {
  long steps = 0;
  const hw::DeviceStatus status = position(axis, steps);
  if (status == hw::DeviceStatus::ok) rad = double(steps) * info_[index(axis)].resolution_rad;
  return status;
}

hw::DeviceStatus PtuProtocol::set_speed_rad_s(PtuAxis axis, double rad_s) {
  if (!initialized()) return hw::DeviceStatus::not_active;
  if (!std::isfinite(rad_s) || rad_s < 0) return hw::DeviceStatus::invalid_argument;
  const double steps = rad_s / info_[index(axis)].resolution_rad;
  if (steps > max_steps) return hw::DeviceStatus::invalid_argument;
  return set_speed(axis, std::lround(steps));
}

hw::DeviceStatus PtuProtocol::await(std::chrono::nanoseconds timeout) {
  if (!initialized()) return hw::DeviceStatus::not_active;
  PtuReply reply;
  return command("A", reply, timeout);
}

hw::DeviceStatus PtuProtocol::halt() {
  if (!initialized()) return hw::DeviceStatus::not_active;
  PtuReply reply;
  return command("H", reply, timeouts_.reply);
}

hw::DeviceStatus PtuProtocol::reset() {
  if (!initialized()) return hw::DeviceStatus::not_active;
  PtuReply reply;
  return command("R", reply, timeouts_.reset);
}

}  // namespace activesense::ptu
