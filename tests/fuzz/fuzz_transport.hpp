#pragma once
// The device side of the serial fuzz targets: a scripted transport that answers each write with
// the next segment of the fuzz input.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "support/scripted_transport.hpp"

namespace activesense::fuzz {

/// A device that answers each write with the next segment of `data`: byte 0 sets how many bytes
/// a read returns at most (1 to 16), then each segment is a length byte and that many bytes.
inline void script_replies(test::ScriptedTransport& unit, const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  unit.chunk = 1 + data[0] % 16;
  for (std::size_t at = 1; at < size;) {
    const std::size_t length = std::min<std::size_t>(data[at], size - at - 1);
    unit.expect(test::ScriptedTransport::Bytes{},
                test::ScriptedTransport::Bytes(data + at + 1, data + at + 1 + length));
    at += 1 + length;
  }
}

}  // namespace activesense::fuzz
