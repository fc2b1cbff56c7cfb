#include "activesense/ptu/ptu_protocol.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "support/scripted_transport.hpp"

using activesense::hw::DeviceStatus;
using activesense::ptu::parse_reply_line;
using activesense::ptu::PtuAxis;
using activesense::ptu::PtuProtocol;
using activesense::ptu::PtuReply;
using activesense::test::ScriptedTransport;

namespace {

constexpr double arcsec = 3.14159265358979323846 / (180.0 * 3600.0);

// The initialisation dialogue of a PTU-D46 (terse mode): 185.1428 arc s per pan step, 46.2857 per
// tilt step, the factory limits.
// With `echo`, the unit repeats the first commands, as it does before "ED" takes effect.
void script_initialisation(ScriptedTransport& unit, bool echo = false) {
  unit.expect("FT ", echo ? "FT *\r\n" : "*\r\n");
  unit.expect("ED ", echo ? "ED *\r\n" : "*\r\n");
  unit.expect("CI ", "*\r\n");
  unit.expect("LE ", "*\r\n");
  // Per axis: resolution, minimum and maximum position, lower and upper speed limit.
  for (const auto& [axis, values] : {std::pair{"P", std::vector<std::string>{"185.1428", "-3090", "3090", "0", "6000"}},
                                     std::pair{"T", std::vector<std::string>{"46.2857", "-3630", "2410", "0", "6000"}}}) {
    const char* items = "RNXLU";
    for (int k = 0; k < 5; ++k) unit.expect(std::string(axis) + items[k] + " ", "* " + values[std::size_t(k)] + "\r\n");
  }
}

// A unit initialised from the script above, its writes cleared.
struct InitialisedPtu {
  ScriptedTransport unit;
  PtuProtocol ptu{unit};
  InitialisedPtu() {
    script_initialisation(unit);
    REQUIRE(ptu.initialize() == DeviceStatus::ok);
    unit.writes.clear();
  }
};

}  // namespace

TEST_CASE("PTU reply lines parse strictly", "[ptu]") {
  PtuReply reply;
  REQUIRE(parse_reply_line("*", reply));
  CHECK(reply.ok);
  CHECK(reply.value.empty());
  REQUIRE(parse_reply_line("* -1234\r", reply));
  CHECK(reply.ok);
  CHECK(reply.value == "-1234");
  REQUIRE(parse_reply_line("! Illegal command argument", reply));
  CHECK_FALSE(reply.ok);
  CHECK(reply.value == "Illegal command argument");
  REQUIRE(parse_reply_line("!T!T!P!P*", reply));
  CHECK(reply.ok);
  CHECK(reply.pan_limit_hits == 2);
  CHECK(reply.tilt_limit_hits == 2);
  CHECK_FALSE(parse_reply_line("", reply));
  CHECK_FALSE(parse_reply_line("garbage", reply));
  CHECK_FALSE(parse_reply_line("!T", reply));  // only a limit hit: not a reply
}

TEST_CASE("PTU initialisation sends the setup commands and reads resolution and limits", "[ptu]") {
  ScriptedTransport unit;
  script_initialisation(unit);
  PtuProtocol ptu(unit);
  REQUIRE(ptu.initialize() == DeviceStatus::ok);
  CHECK(unit.script_done());
  CHECK(unit.unexpected.empty());
  CHECK(unit.written_text() == "FT ED CI LE PR PN PX PL PU TR TN TX TL TU ");
  CHECK(ptu.axis(PtuAxis::pan).resolution_rad == Approx(185.1428 * arcsec).epsilon(1e-12));
  CHECK(ptu.axis(PtuAxis::tilt).resolution_rad == Approx(46.2857 * arcsec).epsilon(1e-12));
  CHECK(ptu.axis(PtuAxis::tilt).min_position == -3630);
  CHECK(ptu.axis(PtuAxis::tilt).max_position == 2410);
  CHECK(ptu.axis(PtuAxis::tilt).max_rad() == Approx(2410 * 46.2857 * arcsec));
  CHECK(ptu.axis(PtuAxis::pan).max_speed == 6000);
}

TEST_CASE("PTU initialisation tolerates the echo the unit sends before ED takes effect", "[ptu]") {
  ScriptedTransport unit;
  script_initialisation(unit, true);
  PtuProtocol ptu(unit);
  CHECK(ptu.initialize() == DeviceStatus::ok);
}

TEST_CASE_METHOD(InitialisedPtu, "PTU commands are sent as the protocol spells them", "[ptu]") {
  unit.expect("TP-500 ", "*\r\n");
  CHECK(ptu.set_position(PtuAxis::tilt, -500) == DeviceStatus::ok);
  unit.expect("PP3090 ", "*\r\n");
  CHECK(ptu.set_position(PtuAxis::pan, 3090) == DeviceStatus::ok);
  unit.expect("TS1000 ", "*\r\n");
  CHECK(ptu.set_speed(PtuAxis::tilt, 1000) == DeviceStatus::ok);
  unit.expect("TP ", "* -498\r\n");
  long steps = 0;
  CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
  CHECK(steps == -498);
  unit.expect("PS ", "* 1000\r\n");
  long speed = 0;
  CHECK(ptu.speed(PtuAxis::pan, speed) == DeviceStatus::ok);
  CHECK(speed == 1000);
  unit.expect("A ", "*\r\n");
  CHECK(ptu.await(std::chrono::seconds(5)) == DeviceStatus::ok);
  unit.expect("H ", "*\r\n");
  CHECK(ptu.halt() == DeviceStatus::ok);
  unit.expect("R ", "!T!T!P!P*\r\n");
  CHECK(ptu.reset() == DeviceStatus::ok);
  CHECK(ptu.limit_hits(PtuAxis::pan) == 2);
  CHECK(ptu.limit_hits(PtuAxis::tilt) == 2);

  // Radians: 0.1 rad of tilt is round(0.1 / (46.2857 arc s)) = 446 steps.
  const long expected = std::lround(0.1 / (46.2857 * arcsec));
  CHECK(expected == 446);
  unit.expect("TP446 ", "*\r\n");
  CHECK(ptu.set_position_rad(PtuAxis::tilt, 0.1) == DeviceStatus::ok);
  unit.expect("TP ", "* 446\r\n");
  double rad = 0;
  CHECK(ptu.position_rad(PtuAxis::tilt, rad) == DeviceStatus::ok);
  CHECK(rad == Approx(446 * 46.2857 * arcsec));
  CHECK(unit.script_done());
  CHECK(unit.unexpected.empty());
}

TEST_CASE_METHOD(InitialisedPtu, "PTU goals and speeds outside the unit's limits are refused before anything is sent",
                 "[ptu]") {  CHECK(ptu.set_position(PtuAxis::tilt, 2411) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_position(PtuAxis::tilt, -3631) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_speed(PtuAxis::pan, 6001) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_speed(PtuAxis::pan, -1) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_position_rad(PtuAxis::tilt, std::nan("")) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_position_rad(PtuAxis::tilt, 1e30) == DeviceStatus::invalid_argument);
  CHECK(ptu.set_speed_rad_s(PtuAxis::tilt, -0.5) == DeviceStatus::invalid_argument);
  CHECK(unit.writes.empty());
}

TEST_CASE("PTU commands before initialisation are refused", "[ptu]") {
  ScriptedTransport unit;
  PtuProtocol ptu(unit);
  long steps = 0;
  CHECK(ptu.set_position(PtuAxis::tilt, 0) == DeviceStatus::not_active);
  CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::not_active);
  CHECK(ptu.await(std::chrono::seconds(1)) == DeviceStatus::not_active);
  CHECK(unit.writes.empty());
}

TEST_CASE_METHOD(InitialisedPtu, "PTU error replies, limit hits, garbage, partial replies and timeouts", "[ptu]") {
  SECTION("an error reply is a fault with the unit's message") {
    unit.expect("TP100 ", "! Illegal command argument\r\n");
    CHECK(ptu.set_position(PtuAxis::tilt, 100) == DeviceStatus::fault);
    CHECK(ptu.last_error().find("Illegal command argument") != std::string::npos);
  }
  SECTION("an asynchronous limit hit before the reply is counted, the reply still read") {
    unit.expect("TP ", "!T\r\n* 2410\r\n");
    long steps = 0;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
    CHECK(steps == 2410);
    CHECK(ptu.limit_hits(PtuAxis::tilt) == 1);
    CHECK(ptu.limit_hits(PtuAxis::pan) == 0);
  }
  SECTION("a reply that arrives a byte at a time") {
    unit.chunk = 1;
    unit.expect("TP ", "* -17\r\n");
    long steps = 0;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
    CHECK(steps == -17);
  }
  SECTION("garbage is an invalid reading, and the next command works") {
    unit.expect("TP ", "#$%garbage\r\n");
    long steps = 0;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::invalid_reading);
    CHECK(ptu.last_error().find("unexpected reply") != std::string::npos);
    unit.expect("TP ", "* 5\r\n");
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
    CHECK(steps == 5);
  }
  SECTION("a value that is not a number is an invalid reading") {
    unit.expect("TP ", "* 12x\r\n");
    long steps = 99;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::invalid_reading);
    CHECK(steps == 99);
  }
  SECTION("a partial reply times out; its rest, arriving late, does not answer the next command") {
    unit.expect("TP ", "* 12");
    long steps = 0;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::timeout);
    CHECK(ptu.last_error().find("no reply") != std::string::npos);
    unit.inject(ScriptedTransport::bytes("34\r\n!T"));  // the late rest, and a limit hit
    unit.expect("TP ", "* 7\r\n");
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
    CHECK(steps == 7);
    CHECK(ptu.limit_hits(PtuAxis::tilt) == 1);
  }
  SECTION("silence is a timeout") {
    unit.expect("A ", "");
    CHECK(ptu.await(std::chrono::milliseconds(1)) == DeviceStatus::timeout);
  }
}

TEST_CASE_METHOD(InitialisedPtu, "PTU reconnects after the port broke", "[ptu]") {  unit.fail_next_write = true;
  CHECK(ptu.set_position(PtuAxis::tilt, 10) == DeviceStatus::fault);
  CHECK_FALSE(ptu.initialized());
  CHECK(ptu.set_position(PtuAxis::tilt, 10) == DeviceStatus::not_active);
  script_initialisation(unit);
  REQUIRE(ptu.initialize() == DeviceStatus::ok);
  CHECK(unit.opens == 2);
  unit.expect("TP10 ", "*\r\n");
  CHECK(ptu.set_position(PtuAxis::tilt, 10) == DeviceStatus::ok);
}

TEST_CASE("PTU initialisation fails clearly on a port that does not open or a unit that reports nonsense",
          "[ptu]") {
  ScriptedTransport unit;
  PtuProtocol ptu(unit);
  unit.refuse_open = true;
  CHECK(ptu.initialize() == DeviceStatus::fault);
  CHECK(ptu.last_error().find("cannot open") != std::string::npos);
  unit.refuse_open = false;
  unit.expect("FT ", "*\r\n");
  unit.expect("ED ", "*\r\n");
  unit.expect("CI ", "*\r\n");
  unit.expect("LE ", "*\r\n");
  unit.expect("PR ", "* 0\r\n");  // zero resolution
  unit.expect("PN ", "* -3090\r\n");
  unit.expect("PX ", "* 3090\r\n");
  unit.expect("PL ", "* 0\r\n");
  unit.expect("PU ", "* 6000\r\n");
  CHECK(ptu.initialize() == DeviceStatus::invalid_reading);
  CHECK_FALSE(ptu.initialized());
}

namespace test_ptu_protocol_hostile {

// The initialisation dialogue with the pan axis's five replies given (resolution, limits, speeds).
void script_pan_replies(ScriptedTransport& unit, const std::vector<std::string>& pan) {
  for (const char* setup : {"FT ", "ED ", "CI ", "LE "}) unit.expect(setup, "*\r\n");
  const char* items = "RNXLU";
  for (int k = 0; k < 5; ++k) unit.expect(std::string("P") + items[k] + " ", "* " + pan[std::size_t(k)] + "\r\n");
}

}  // namespace test_ptu_protocol_hostile

TEST_CASE("PTU replies out of range are invalid readings and never converted", "[ptu]") {
  using test_ptu_protocol_hostile::script_pan_replies;
  for (const auto& pan : std::vector<std::vector<std::string>>{
           {"185.1428", "-1e30", "1e30", "0", "6000"},  // lround made these LONG_MIN
           {"185.1428", "0.1", "0.4", "0", "6000"},     // rounded to [0, 0]
           {"185.1428", "-3090", "3090", "0", "1e300"},
           {"1e300", "-3090", "3090", "0", "6000"},     // a step of more than a degree
           {"185.1428", "-3090", "3090", "-5", "6000"}}) {
    INFO(pan[0] << " " << pan[1] << " " << pan[2] << " " << pan[3] << " " << pan[4]);
    ScriptedTransport unit;
    PtuProtocol ptu(unit);
    script_pan_replies(unit, pan);
    CHECK(ptu.initialize() == DeviceStatus::invalid_reading);
    CHECK_FALSE(ptu.initialized());
    CHECK(ptu.last_error().find("impossible pan axis") != std::string::npos);
  }
}

TEST_CASE_METHOD(InitialisedPtu, "PTU position replies beyond 1e9 steps or not whole are invalid readings", "[ptu]") {
  for (const char* reply : {"* 1e300\r\n", "* -1e10\r\n", "* 12.5\r\n"}) {
    INFO(reply);
    unit.expect("TP ", reply);
    long steps = 99;
    CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::invalid_reading);
    CHECK(steps == 99);
    CHECK(ptu.last_error().find("not an integer of at most 1e9 steps") != std::string::npos);
  }
  unit.expect("TP ", "* -1000000000\r\n");
  long steps = 0;
  CHECK(ptu.position(PtuAxis::tilt, steps) == DeviceStatus::ok);
  CHECK(steps == -1000000000);
}
