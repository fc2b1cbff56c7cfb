#include <catch2/catch.hpp>

#include <cmath>

#include "activesense/dynamixel/bus.hpp"
#include "activesense/dynamixel/servo_gripper.hpp"
#include "activesense/dynamixel/servo_joint.hpp"
#include "support/scripted_transport.hpp"

using activesense::hw::DeviceStatus;
using activesense::test::ScriptedTransport;
namespace dxl = activesense::dynamixel;
using Bytes = std::vector<std::uint8_t>;

namespace {

// a followed by b (push_back: GCC 12's -Warray-bounds misfires on vector::insert here).
Bytes joined(Bytes a, const Bytes& b) {
  for (const std::uint8_t byte : b) a.push_back(byte);
  return a;
}

Bytes status_packet(std::uint8_t id, std::uint8_t error, const Bytes& parameters) {
  return dxl::encode_packet(id, dxl::Instruction::status, joined({error}, parameters));
}

Bytes read_packet(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  return dxl::encode_packet(id, dxl::Instruction::read,
                            {std::uint8_t(address & 0xFF), std::uint8_t(address >> 8), std::uint8_t(length & 0xFF),
                             std::uint8_t(length >> 8)});
}

Bytes write_packet(std::uint8_t id, std::uint16_t address, const Bytes& data) {
  return dxl::encode_packet(id, dxl::Instruction::write,
                            joined({std::uint8_t(address & 0xFF), std::uint8_t(address >> 8)}, data));
}

// The feedback block (items 122..135) of a servo: moving, current, position.
Bytes feedback(bool moving, std::int16_t current, std::int32_t position) {
  Bytes block(14, 0);
  block[0] = moving ? 1 : 0;
  const auto c = dxl::little_endian(static_cast<std::uint16_t>(current), 2);
  std::copy(c.begin(), c.end(), block.begin() + 4);
  const auto p = dxl::little_endian(static_cast<std::uint32_t>(position), 4);
  std::copy(p.begin(), p.end(), block.begin() + 10);
  return block;
}

// prepare(): ping, max and min position limit.
void script_prepare(ScriptedTransport& bus, std::uint8_t id, std::uint32_t min_steps, std::uint32_t max_steps) {
  bus.expect(dxl::encode_packet(id, dxl::Instruction::ping, {}), status_packet(id, 0, {0x06, 0x04, 0x26}));
  bus.expect(read_packet(id, 48, 4), status_packet(id, 0, dxl::little_endian(max_steps, 4)));
  bus.expect(read_packet(id, 52, 4), status_packet(id, 0, dxl::little_endian(min_steps, 4)));
}

}  // namespace

TEST_CASE("Dynamixel packets match the published Protocol 2.0 examples byte for byte", "[dynamixel]") {
  // The e-manual's examples (Protocol 2.0, "Instruction Details"), CRCs included.
  CHECK(dxl::encode_packet(1, dxl::Instruction::ping, {}) == Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E});
  CHECK(read_packet(1, 132, 4) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15});
  CHECK(write_packet(1, 116, {0x00, 0x02, 0x00, 0x00}) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89});
  CHECK(dxl::encode_packet(dxl::broadcast_id, dxl::Instruction::sync_read, {0x84, 0x00, 0x04, 0x00, 0x01, 0x02}) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA});
  CHECK(dxl::encode_packet(dxl::broadcast_id, dxl::Instruction::sync_write,
                           {0x74, 0x00, 0x04, 0x00, 0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00}) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00, 0x01, 0x96,
              0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87});
  // Status packets: the ping reply of an XM430-W210 (model 1030, firmware 38), a read of 166.
  CHECK(status_packet(1, 0, {0x06, 0x04, 0x26}) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D});
  CHECK(status_packet(1, 0, {0xA6, 0x00, 0x00, 0x00}) ==
        Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0});
  CHECK(status_packet(1, 0, {}) == Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C});
}

TEST_CASE("Dynamixel byte stuffing: FF FF FD in the body gets an FD, counted and removed again", "[dynamixel]") {
  const Bytes body{0x74, 0x00, 0xFF, 0xFF, 0xFD, 0x00};
  const Bytes packet = dxl::encode_packet(1, dxl::Instruction::write, body);
  // instruction + 6 body bytes + stuffed FD + CRC = 10
  CHECK(packet[5] == 10);
  CHECK(packet.size() == 7 + 10);
  CHECK(Bytes(packet.begin() + 8, packet.begin() + 15) == Bytes{0x74, 0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x00});
  dxl::PacketParser parser;
  parser.feed(packet.data(), packet.size());
  dxl::Packet parsed;
  REQUIRE(parser.next(parsed) == dxl::PacketParser::Result::packet);
  CHECK(parsed.id == 1);
  CHECK(parsed.instruction == 0x03);
  CHECK(parsed.body == body);
  // A body that itself holds FF FF FD FD survives the round trip too.
  const Bytes tricky{0xFF, 0xFF, 0xFD, 0xFD, 0xFD};
  const Bytes stuffed = dxl::encode_packet(2, dxl::Instruction::write, tricky);
  parser.feed(stuffed.data(), stuffed.size());
  REQUIRE(parser.next(parsed) == dxl::PacketParser::Result::packet);
  CHECK(parsed.body == tricky);
}

TEST_CASE("Dynamixel parser: leading garbage, split packets, bad CRCs and impossible lengths", "[dynamixel]") {
  dxl::PacketParser parser;
  dxl::Packet packet;
  const Bytes good = status_packet(3, 0, {0x01, 0x02});
  SECTION("garbage before the header is skipped") {
    const Bytes noise{0x00, 0xFF, 0x13, 0xFF, 0xFF};
    parser.feed(noise.data(), noise.size());
    CHECK(parser.next(packet) == dxl::PacketParser::Result::incomplete);
    parser.feed(good.data(), good.size());
    REQUIRE(parser.next(packet) == dxl::PacketParser::Result::packet);
    CHECK(packet.id == 3);
  }
  SECTION("a packet split anywhere is reassembled") {
    for (std::size_t split = 1; split < good.size(); ++split) {
      parser.clear();
      parser.feed(good.data(), split);
      CHECK(parser.next(packet) == dxl::PacketParser::Result::incomplete);
      parser.feed(good.data() + split, good.size() - split);
      REQUIRE(parser.next(packet) == dxl::PacketParser::Result::packet);
      CHECK(packet.body == Bytes{0x00, 0x01, 0x02});
    }
  }
  SECTION("a wrong CRC is reported and the next packet still found") {
    Bytes bad = good;
    bad.back() ^= 0x01;
    parser.feed(bad.data(), bad.size());
    parser.feed(good.data(), good.size());
    CHECK(parser.next(packet) == dxl::PacketParser::Result::crc_error);
    REQUIRE(parser.next(packet) == dxl::PacketParser::Result::packet);
    CHECK(packet.id == 3);
  }
  SECTION("an impossible length is malformed") {
    const Bytes bad{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x01, 0x00, 0x55};
    parser.feed(bad.data(), bad.size());
    CHECK(parser.next(packet) == dxl::PacketParser::Result::malformed);
  }
}

TEST_CASE("Dynamixel bus: ping, read, write, sync read and sync write", "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  REQUIRE(bus.open() == DeviceStatus::ok);

  wire.expect(dxl::encode_packet(1, dxl::Instruction::ping, {}), status_packet(1, 0, {0x06, 0x04, 0x26}));
  dxl::PingReply ping;
  REQUIRE(bus.ping(1, ping) == DeviceStatus::ok);
  CHECK(ping.model_number == 1030);
  CHECK(ping.firmware_version == 38);

  wire.expect(read_packet(1, 132, 4), status_packet(1, 0, {0xA6, 0x00, 0x00, 0x00}));
  std::uint32_t position = 0;
  REQUIRE(bus.read_value(1, 132, 4, position) == DeviceStatus::ok);
  CHECK(position == 166);

  wire.expect(write_packet(1, 116, {0x00, 0x02, 0x00, 0x00}), status_packet(1, 0, {}));
  CHECK(bus.write_value(1, 116, 4, 512) == DeviceStatus::ok);

  wire.expect(dxl::encode_packet(dxl::broadcast_id, dxl::Instruction::sync_read, {0x84, 0x00, 0x04, 0x00, 0x01, 0x02}),
              joined(status_packet(1, 0, {0xA6, 0x00, 0x00, 0x00}), status_packet(2, 0, {0x1F, 0x08, 0x00, 0x00})));
  std::vector<Bytes> blocks;
  REQUIRE(bus.sync_read(132, 4, {1, 2}, blocks) == DeviceStatus::ok);
  CHECK(dxl::from_little_endian(blocks[0].data(), 4) == 166);
  CHECK(dxl::from_little_endian(blocks[1].data(), 4) == 2079);

  wire.expect(dxl::encode_packet(dxl::broadcast_id, dxl::Instruction::sync_write,
                                 {0x74, 0x00, 0x04, 0x00, 0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00}),
              Bytes{});
  CHECK(bus.sync_write(116, 4, {1, 2}, {dxl::little_endian(150, 4), dxl::little_endian(170, 4)}) == DeviceStatus::ok);
  CHECK(bus.sync_write(116, 4, {1, 2}, {dxl::little_endian(150, 4)}) == DeviceStatus::invalid_argument);
  CHECK(wire.script_done());
  CHECK(wire.unexpected.empty());
}

TEST_CASE("Dynamixel bus: servo errors, alerts, silence, wrong lengths, other servos' replies, reconnects",
          "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  REQUIRE(bus.open() == DeviceStatus::ok);
  std::uint32_t value = 0;

  SECTION("an error number is a fault with its text") {
    wire.expect(write_packet(1, 116, dxl::little_endian(99999, 4)), status_packet(1, 0x04, {}));
    CHECK(bus.write_value(1, 116, 4, 99999) == DeviceStatus::fault);
    CHECK(bus.last_error() == "servo 1: data range error");
  }
  SECTION("the alert bit delivers the data and is reported") {
    wire.expect(read_packet(1, 70, 1), status_packet(1, 0x80, {0x20}));
    CHECK(bus.read_value(1, 70, 1, value) == DeviceStatus::ok);
    CHECK(value == 0x20);  // overload
    CHECK(bus.alert());
  }
  SECTION("silence is a timeout") {
    wire.expect(read_packet(1, 132, 4), Bytes{});
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::timeout);
    CHECK(bus.last_error() == "servo 1 did not answer in time");
  }
  SECTION("a reply that arrives a byte at a time") {
    wire.chunk = 1;
    wire.expect(read_packet(1, 132, 4), status_packet(1, 0, {0x10, 0x00, 0x00, 0x00}));
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::ok);
    CHECK(value == 16);
  }
  SECTION("a reply of the wrong length is an invalid reading") {
    wire.expect(read_packet(1, 132, 4), status_packet(1, 0, {0x10, 0x00}));
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::invalid_reading);
  }
  SECTION("a corrupted reply is an invalid reading") {
    Bytes bad = status_packet(1, 0, {0x10, 0x00, 0x00, 0x00});
    bad[9] ^= 0xFF;
    wire.expect(read_packet(1, 132, 4), bad);
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::invalid_reading);
    CHECK(bus.last_error().find("CRC") != std::string::npos);
  }
  SECTION("another servo's late reply is skipped") {
    wire.expect(read_packet(1, 132, 4),
                joined(status_packet(2, 0, {0x01, 0x00, 0x00, 0x00}), status_packet(1, 0, {0x02, 0x00, 0x00, 0x00})));
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::ok);
    CHECK(value == 2);
  }
  SECTION("a broken port is a fault; open() reconnects") {
    wire.fail_next_write = true;
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::fault);
    CHECK_FALSE(bus.is_open());
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::fault);
    REQUIRE(bus.open() == DeviceStatus::ok);
    wire.expect(read_packet(1, 132, 4), status_packet(1, 0, {0x03, 0x00, 0x00, 0x00}));
    CHECK(bus.read_value(1, 132, 4, value) == DeviceStatus::ok);
    CHECK(value == 3);
  }
  SECTION("sizes other than 1, 2, 4 bytes are refused") {
    CHECK(bus.read_value(1, 132, 3, value) == DeviceStatus::invalid_argument);
    CHECK(wire.writes.empty());
  }
}

TEST_CASE("Dynamixel servo joint: limits read at prepare bound every command, units converted", "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  dxl::ServoJoint joint(bus, 5);
  CHECK(joint.command(0.0, 0.0, std::chrono::milliseconds(10)) == DeviceStatus::not_active);
  script_prepare(wire, 5, 1024, 3072);  // +-90 deg about the centre
  REQUIRE(joint.prepare() == DeviceStatus::ok);
  CHECK(joint.identity().model_number == 1030);
  CHECK(joint.min_rad() == Approx(-3.14159265358979 / 2));
  CHECK(joint.max_rad() == Approx(3.14159265358979 / 2));

  wire.writes.clear();
  CHECK(joint.command(1.6, 0.0, std::chrono::milliseconds(10)) == DeviceStatus::invalid_argument);
  CHECK(joint.command(std::nan(""), 0.0, std::chrono::milliseconds(10)) == DeviceStatus::invalid_argument);
  CHECK(joint.command(0.1, -1.0, std::chrono::milliseconds(10)) == DeviceStatus::invalid_argument);
  CHECK(wire.writes.empty());

  wire.expect(write_packet(5, 64, {1}), status_packet(5, 0, {}));
  CHECK(joint.set_enabled(true) == DeviceStatus::ok);
  // 0.5 rad/s = 4.775 rev/min = 21 units of 0.229; 0.25 rad = 2048 + 163 steps.
  wire.expect(write_packet(5, 112, dxl::little_endian(21, 4)), status_packet(5, 0, {}));
  wire.expect(write_packet(5, 116, dxl::little_endian(2211, 4)), status_packet(5, 0, {}));
  CHECK(joint.command(0.25, 0.5, std::chrono::milliseconds(10)) == DeviceStatus::ok);
  // The same speed again is not re-sent.
  wire.expect(write_packet(5, 116, dxl::little_endian(1885, 4)), status_packet(5, 0, {}));
  CHECK(joint.command(-0.25, 0.5, std::chrono::milliseconds(10)) == DeviceStatus::ok);

  wire.expect(read_packet(5, 122, 14), status_packet(5, 0, feedback(true, 12, 1900)));
  activesense::hw::JointReading reading;
  REQUIRE(joint.read(reading, std::chrono::milliseconds(10)) == DeviceStatus::ok);
  CHECK(reading.moving);
  CHECK(reading.angle_rad == Approx((1900 - 2048) * 2 * 3.14159265358979 / 4096));
  CHECK(wire.script_done());
  CHECK(wire.unexpected.empty());
}

TEST_CASE("Dynamixel joint: a servo reporting impossible limits is an invalid reading", "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  dxl::ServoJoint joint(bus, 1);
  script_prepare(wire, 1, 3000, 1000);
  CHECK(joint.prepare() == DeviceStatus::invalid_reading);
  CHECK(joint.set_enabled(true) == DeviceStatus::not_active);
}

TEST_CASE("Dynamixel gripper: current-limited closing, holding detected from the stalled jaw's current",
          "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  dxl::ServoGripperSettings settings;  // jaw 1, lift 2, 300 mA closing, 150 mA holding
  dxl::ServoGripper gripper(bus, settings);
  script_prepare(wire, 1, 0, 4095);
  script_prepare(wire, 2, 0, 4095);
  wire.expect(write_packet(1, 64, {0}), status_packet(1, 0, {}));
  wire.expect(write_packet(1, 11, {5}), status_packet(1, 0, {}));
  wire.expect(write_packet(1, 102, dxl::little_endian(112, 2)), status_packet(1, 0, {}));  // 300 / 2.69
  wire.expect(write_packet(1, 64, {1}), status_packet(1, 0, {}));
  wire.expect(write_packet(2, 64, {1}), status_packet(2, 0, {}));
  REQUIRE(activesense::hw::bring_up(gripper) == DeviceStatus::ok);
  REQUIRE(wire.script_done());

  const auto steps = [&](double rad) { return static_cast<std::int32_t>(std::lround(settings.units.to_steps(rad))); };
  wire.expect(write_packet(1, 116, dxl::little_endian(static_cast<std::uint32_t>(steps(settings.jaw_closed_rad)), 4)),
              status_packet(1, 0, {}));
  REQUIRE(gripper.close(std::chrono::milliseconds(10)) == DeviceStatus::ok);
  activesense::hw::GripperState state;
  const auto latest = activesense::hw::ReadingTime::latest();
  SECTION("a stamp older than the reading tolerance: too_old, and nothing is read") {
    const auto now = activesense::core::Stamp::from_steady(std::chrono::steady_clock::now());
    const auto stale = now - gripper.reading_tolerance - std::chrono::milliseconds(50);
    CHECK(gripper.read_state(state, activesense::hw::ReadingTime::at(stale), std::chrono::milliseconds(10)) ==
          DeviceStatus::too_old);
    CHECK(wire.script_done());
  }
  SECTION("stalled short of closed with a high current: holding") {
    wire.expect(read_packet(1, 122, 14), status_packet(1, 0, feedback(false, -80, steps(0.1))));  // 215 mA
    wire.expect(read_packet(2, 122, 14), status_packet(2, 0, feedback(false, 0, steps(0.0))));
    REQUIRE(gripper.read_state(state, latest, std::chrono::milliseconds(10)) == DeviceStatus::ok);
    CHECK(state.closed);
    CHECK(state.holding);
    CHECK_FALSE(state.busy);
    CHECK(std::isnan(state.grip_position_m));
  }
  SECTION("closed all the way: nothing between the jaws") {
    wire.expect(read_packet(1, 122, 14), status_packet(1, 0, feedback(false, -80, steps(settings.jaw_closed_rad))));
    wire.expect(read_packet(2, 122, 14), status_packet(2, 0, feedback(false, 0, steps(0.0))));
    REQUIRE(gripper.read_state(state, latest, std::chrono::milliseconds(10)) == DeviceStatus::ok);
    CHECK_FALSE(state.holding);
  }
  SECTION("still closing: busy, not holding") {
    wire.expect(read_packet(1, 122, 14), status_packet(1, 0, feedback(true, -20, steps(0.4))));
    wire.expect(read_packet(2, 122, 14), status_packet(2, 0, feedback(false, 0, steps(0.0))));
    REQUIRE(gripper.read_state(state, latest, std::chrono::milliseconds(10)) == DeviceStatus::ok);
    CHECK(state.busy);
    CHECK_FALSE(state.holding);
  }
}

TEST_CASE("Dynamixel gripper: positions outside the servos' limits fail configure", "[dynamixel]") {
  ScriptedTransport wire;
  dxl::DynamixelBus bus(wire);
  dxl::ServoGripperSettings settings;
  settings.jaw_open_rad = 3.0;  // beyond +90 deg
  dxl::ServoGripper gripper(bus, settings);
  script_prepare(wire, 1, 1024, 3072);
  script_prepare(wire, 2, 1024, 3072);
  CHECK(gripper.configure() == DeviceStatus::invalid_argument);
  CHECK_FALSE(gripper.active());
}
