// Dynamixel Protocol 2.0 (adapters/dynamixel): the packet parser over the raw fuzz input, and the
// bus answered by a device that replies with it. Nothing throws; the parser makes progress on
// every call, and a packet it returns encodes and parses back to itself; an ok read delivers
// exactly the bytes asked, from every servo asked.
#include "activesense/dynamixel/bus.hpp"
#include "activesense/dynamixel/packet.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_transport.hpp"

namespace {

namespace dx = activesense::dynamixel;

void check_parser(const std::uint8_t* data, std::size_t size) {
  dx::PacketParser parser;
  parser.feed(data, size);
  dx::Packet packet;
  for (std::size_t calls = 0;; ++calls) {
    ACTIVESENSE_FUZZ_REQUIRE(calls <= size + 1);  // each call consumes bytes or reports incomplete
    const std::size_t before = parser.buffered();
    const auto result = parser.next(packet);
    if (result == dx::PacketParser::Result::incomplete) break;
    ACTIVESENSE_FUZZ_REQUIRE(parser.buffered() < before);
    if (result != dx::PacketParser::Result::packet) continue;
    const auto bytes = dx::encode_packet(packet.id, dx::Instruction(packet.instruction), packet.body);
    dx::PacketParser again;
    again.feed(bytes.data(), bytes.size());
    dx::Packet copy;
    ACTIVESENSE_FUZZ_REQUIRE(again.next(copy) == dx::PacketParser::Result::packet);
    ACTIVESENSE_FUZZ_REQUIRE(copy.id == packet.id && copy.instruction == packet.instruction && copy.body == packet.body);
    ACTIVESENSE_FUZZ_REQUIRE(again.buffered() == 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  check_parser(data, size);
  as::test::ScriptedTransport unit;
  as::fuzz::script_replies(unit, data, size);
  dx::DynamixelBus bus(unit, std::chrono::milliseconds(1));
  if (bus.open() != as::hw::DeviceStatus::ok) return 0;
  dx::PingReply ping;
  (void)bus.ping(1, ping);
  std::vector<std::uint8_t> bytes;
  if (bus.read(1, 132, 4, bytes) == as::hw::DeviceStatus::ok) ACTIVESENSE_FUZZ_REQUIRE(bytes.size() == 4);
  std::vector<std::vector<std::uint8_t>> each;
  if (bus.sync_read(132, 4, {1, 2}, each) == as::hw::DeviceStatus::ok) {
    ACTIVESENSE_FUZZ_REQUIRE(each.size() == 2 && each[0].size() == 4 && each[1].size() == 4);
  }
  std::uint32_t value = 0;
  (void)bus.read_value(2, 146, 1, value);
  (void)bus.write_value(1, 116, 4, 2048);
  return 0;
}
