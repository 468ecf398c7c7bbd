#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <fstream>
#include <random>

#include "visatec/robot/protocol.hpp"

using namespace visatec;
using namespace visatec::robot;
using protocol::Message;

TEST_CASE("protocol: a message encodes to one checksummed line and decodes back", "[robot][protocol]") {
  Message move{"MOVE_TO", 42, {}};
  protocol::append_pose(move.fields, Pose::from_array({0.1, -0.2, 0.45, 0.0, 3.14159, -1e-9}));
  const std::string line = protocol::encode(move);
  REQUIRE(line.back() == '\n');
  REQUIRE(line.find('\n') == line.size() - 1);
  REQUIRE(line.rfind("MOVE_TO 42 0.10000000000000001 ", 0) == 0);
  const std::string body = line.substr(0, line.size() - 1);
  REQUIRE(protocol::decode(body) == move);
  // A CRLF peer is fine too: the channel strips CR, decode sees the same body.
  REQUIRE(protocol::decode(line.substr(0, line.size() - 1)).verb == "MOVE_TO");
}

TEST_CASE("protocol: the checksum is the XOR of the body bytes", "[robot][protocol]") {
  // 'A' ^ 'B' = 0x03, then ' ' (0x20), '1' (0x31): 0x03 ^ 0x20 ^ 0x31 = 0x12.
  REQUIRE(protocol::checksum("AB 1") == 0x12);
  REQUIRE(protocol::encode({"AB", 1, {}}) == "AB 1*12\n");
  REQUIRE(protocol::decode("AB 1*12").verb == "AB");
}

TEST_CASE("protocol: numbers round-trip exactly through their text form", "[robot][protocol]") {
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> uniform(-10.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const double x = uniform(generator) * std::pow(10.0, (i % 21) - 10);
    REQUIRE(protocol::parse_number(protocol::format_number(x)) == x);
  }
  for (double x : {0.0, -0.0, std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), M_PI, 0.1})
    REQUIRE(protocol::parse_number(protocol::format_number(x)) == x);
  // And a whole pose through a message line.
  const Pose pose = Pose::from_array({0.123456789012345678, 1.0 / 3.0, -2.0 / 7.0, 0.7, -0.3, 1e-17});
  Message message{"DONE", 3, {"1"}};
  protocol::append_pose(message.fields, pose);
  const std::string line = protocol::encode(message);
  const Pose back = protocol::parse_pose(protocol::decode(line.substr(0, line.size() - 1)), 1);
  REQUIRE(back.to_array() == pose.to_array());
}

TEST_CASE("protocol: garbage lines are rejected with the reason", "[robot][protocol]") {
  const std::string good = protocol::encode({"STATE", 5, {}});
  const std::string body = good.substr(0, good.size() - 1);  // "STATE 5*XX"
  auto rejects = [](const std::string& line, const char* reason) {
    INFO(line);
    try {
      protocol::decode(line);
      FAIL("accepted garbage");
    } catch (const RobotError& e) {
      REQUIRE(e.code() == ErrorCode::Protocol);
      REQUIRE_THAT(e.what(), Catch::Contains(reason));
    }
  };
  rejects("STATE 5", "no checksum");
  rejects("STATE 5*", "no checksum");
  rejects("STATE 5*ZZ", "two hex digits");
  rejects("STATE 6" + body.substr(7), "wrong checksum");  // one changed byte
  rejects("\x01\x7f\xfe@@ garbage \xff", "not printable ASCII");
  rejects(std::string(600, 'A'), "longer than");
  std::string lower = "state 5";
  rejects(lower + "*" + [&] { char b[3]; std::snprintf(b, 3, "%02X", protocol::checksum(lower)); return std::string(b); }(),
          "upper case");
  auto with_checksum = [](const std::string& b) {
    char tail[4];
    std::snprintf(tail, sizeof tail, "*%02X", protocol::checksum(b));
    return b + tail;
  };
  rejects(with_checksum("STATE"), "no request id");
  rejects(with_checksum("STATE x1"), "request id is not a number");
  rejects(with_checksum("STATE  5"), "empty field");
  rejects(with_checksum("STATE 5 "), "empty field");
  // Found by the robot_protocol fuzz target: a '*' inside a field, which
  // encode refuses, so the decoded message could not be sent back.
  rejects(with_checksum("STAROBOT 2 0*4TIMEOUT"), "'*' before the checksum");
  // The good line itself still decodes.
  REQUIRE(protocol::decode(body).id == 5);
}

TEST_CASE("protocol: fields that would break framing cannot be encoded", "[robot][protocol]") {
  REQUIRE_THROWS_AS(protocol::encode({"ERR", 1, {"two words"}}), RobotError);
  REQUIRE_THROWS_AS(protocol::encode({"ERR", 1, {"star*"}}), RobotError);
  REQUIRE_THROWS_AS(protocol::encode({"ERR", 1, {""}}), RobotError);
  REQUIRE_THROWS_AS(protocol::encode({"ERR", 1, {"new\nline"}}), RobotError);
  // Free text goes through append_text, which makes it safe.
  Message error{"ERR", 1, {"LIMIT"}};
  protocol::append_text(error.fields, "tool z = 2 m *is* outside\n the box");
  const std::string line = protocol::encode(error);
  REQUIRE(protocol::join_text(protocol::decode(line.substr(0, line.size() - 1)), 1) == "tool z = 2 m ?is? outside the box");
}

TEST_CASE("protocol: strict number fields", "[robot][protocol]") {
  REQUIRE(protocol::parse_number("-1.5e-3") == -1.5e-3);
  REQUIRE_THROWS_AS(protocol::parse_number("1.5x"), RobotError);
  REQUIRE_THROWS_AS(protocol::parse_number("nan"), RobotError);
  REQUIRE_THROWS_AS(protocol::parse_number("inf"), RobotError);
  REQUIRE_THROWS_AS(protocol::parse_number(""), RobotError);
  REQUIRE(protocol::parse_integer("17") == 17);
  REQUIRE_THROWS_AS(protocol::parse_integer("1.0"), RobotError);
  REQUIRE_THROWS_AS(protocol::parse_pose({"DONE", 1, {"1", "2"}}, 0), RobotError);
}

TEST_CASE("protocol: error codes map to names and back", "[robot][protocol]") {
  for (auto code : {ErrorCode::Rejected, ErrorCode::Protocol, ErrorCode::Timeout, ErrorCode::LinkLost, ErrorCode::Stopped,
                    ErrorCode::Busy, ErrorCode::Version, ErrorCode::Config})
    REQUIRE(protocol::error_from_name(protocol::error_name(code)) == code);
  REQUIRE_FALSE(protocol::error_from_name("NOPE").has_value());
}

TEST_CASE("protocol: every example line in robot/PROTOCOL.md decodes", "[robot][protocol]") {
  std::ifstream document(VISATEC_SOURCE_DIR "/robot/PROTOCOL.md");
  REQUIRE(document.good());
  std::string line;
  int examples = 0;
  while (std::getline(document, line)) {
    if (line.rfind("    C: ", 0) != 0 && line.rfind("    R: ", 0) != 0) continue;
    if (line.find('*') == std::string::npos || line.find(" id") != std::string::npos) continue;  // grammar lines
    INFO(line);
    const Message message = protocol::decode(line.substr(7));
    REQUIRE(protocol::encode(message) == line.substr(7) + "\n");
    ++examples;
  }
  REQUIRE(examples >= 9);
}
