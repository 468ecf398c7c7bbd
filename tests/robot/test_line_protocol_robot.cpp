// Client <-> in-process controller, over loopback TCP and over a pty.
#include <catch2/catch.hpp>

#include <thread>

#include "robot_test_support.hpp"

using namespace visatec;
using namespace visatec::robot;
using namespace visatec::robot::testing;

TEST_CASE("line protocol robot: moves, reads state and stops over tcp and pty", "[robot][link]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ServedController served(link);
  auto robot = served.client();
  const RobotState start = robot->state();
  REQUIRE(start.wMt.to_array() == test_start().to_array());
  REQUIRE(start.sequence == 0);
  REQUIRE(robot->sessions_opened() == 1);

  const Pose target = Pose::from_array({0.05, 0.02, 0.5, 0, 0.1, 0});
  REQUIRE(robot->move_to(target).wMt.to_array() == target.to_array());
  const RobotState moved = robot->move_by(step_x(0.03));
  REQUIRE(moved.sequence == 2);
  REQUIRE(moved.wMt.to_array() == (target * step_x(0.03)).to_array());
  REQUIRE(robot->stop().sequence == 2);
  REQUIRE(robot->state().wMt.to_array() == served.controller.state().wMt.to_array());
  REQUIRE(served.controller.executed_motions().size() == 2);
  REQUIRE(robot->sessions_opened() == 1);  // one session throughout
}

TEST_CASE("line protocol robot: a motion with a duration sends heartbeats and completes", "[robot][link]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  auto options = ServedController::default_options();
  options.motion_duration_s = 0.4;  // longer than the 0.3 s heartbeat timeout: only BEATs keep it alive
  ServedController served(link, options);
  auto robot = served.client();
  REQUIRE(robot->move_by(step_x(0.02)).sequence == 1);
  REQUIRE(robot->move_by(step_x(0.02)).wMt.translation.x() == Approx(0.04));
}

TEST_CASE("line protocol robot: the client rejects out-of-limit motions before sending them", "[robot][link][limits]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  // The controller would allow it: only the client's check can stop this motion.
  auto options = ServedController::default_options();
  options.limits.max_step_translation = 1.0;
  ServedController served(link, options);
  auto robot = served.client();
  const RobotError e = require_robot_error([&] { robot->move_by(step_x(0.15)); });
  REQUIRE(e.code() == ErrorCode::Rejected);
  REQUIRE_THAT(e.what(), Catch::Contains("rejected by the client"));
  REQUIRE(served.controller.executed_motions().empty());
  // The link stays usable after a rejection.
  REQUIRE(robot->move_by(step_x(0.05)).sequence == 1);
  REQUIRE(robot->sessions_opened() == 1);
}

TEST_CASE("line protocol robot: the controller rejects too when the client's check is bypassed", "[robot][link][limits]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ServedController served(link);
  // A client with far looser limits than the controller: its own check passes.
  SafetyLimits loose;
  loose.workspace_min = {-10, -10, -10};
  loose.workspace_max = {10, 10, 10};
  loose.max_step_translation = 5;
  loose.max_step_rotation = 3;
  auto robot = served.client(loose);
  for (const Pose& bad : {Pose::from_array({0, 0, 0.95, 0, 0, 0}),      // above the box, in one step
                          Pose::from_array({0.3, 0, 0.45, 0, 0, 0}),    // inside, but a 0.3 m step
                          Pose::from_array({0, 0, 0.45, 0.0, 0.0, 1.0})}) {  // a 1 rad turn
    const RobotError e = require_robot_error([&] { robot->move_to(bad); });
    REQUIRE(e.code() == ErrorCode::Rejected);
    REQUIRE_THAT(e.what(), Catch::Contains("controller") && Catch::Contains("rejected"));
  }
  REQUIRE(served.controller.executed_motions().empty());
  REQUIRE(served.controller.state().wMt.to_array() == test_start().to_array());
  REQUIRE(robot->move_by(step_x(0.05)).sequence == 1);  // still the same healthy session
  REQUIRE(robot->sessions_opened() == 1);
}

TEST_CASE("line protocol robot: raw garbage and raw out-of-limit requests never move the controller", "[robot][link][limits]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ServedController served(link);
  // Speak the protocol by hand, no client library checks at all.
  auto transport = link == Link::Tcp ? make_tcp_transport(served.connection) : make_serial_transport(served.connection);
  LineChannel channel(transport->open(deadline_after(0.5)), "raw");
  auto exchange = [&](const std::string& bytes) {
    channel.write(bytes, deadline_after(0.5));
    const auto line = channel.read_line(deadline_after(0.5));
    REQUIRE(line.has_value());
    return protocol::decode(*line);
  };
  REQUIRE(exchange(protocol::encode({"MOVE_TO", 1, {"0", "0", "0.5", "0", "0", "0"}})).fields[0] == "SESSION");
  REQUIRE(exchange(protocol::encode({"HELLO", 2, {"VISATEC-ROBOT", "1"}})).verb == "WELCOME");
  REQUIRE(exchange("\x02garbage\xff\n").fields[0] == "SYNTAX");
  REQUIRE(exchange("MOVE_TO 3 0 0 0.5 0 0 0*00\n").fields[0] == "SYNTAX");  // wrong checksum
  REQUIRE(exchange(protocol::encode({"MOVE_TO", 4, {"0", "0", "0.95", "0", "0", "0"}})).fields[0] == "LIMIT");
  REQUIRE(exchange(protocol::encode({"MOVE_TO", 5, {"0", "0"}})).fields[0] == "SYNTAX");
  REQUIRE(exchange(protocol::encode({"DANCE", 6, {}})).fields[0] == "SYNTAX");
  REQUIRE(exchange(protocol::encode({"HELLO", 7, {"VISATEC-ROBOT", "99"}})).fields[0] == "VERSION");
  REQUIRE(served.controller.executed_motions().empty());
  REQUIRE(served.controller.garbled_messages() == 2);
}

TEST_CASE("line protocol robot: no controller is a clear link error, not a hang", "[robot][link]") {
  // A port nobody listens on: bind one, learn its number, close it.
  int port = 0;
  {
    SimulatedController probe(ServedController::default_options());
    port = probe.listen_tcp();
  }
  LineProtocolRobot robot(make_tcp_transport("127.0.0.1:" + std::to_string(port)), test_limits(), fast_timeouts());
  const RobotError e = require_robot_error([&] { robot.state(); });
  REQUIRE(e.code() == ErrorCode::LinkLost);
  REQUIRE_THAT(e.what(), Catch::Contains("connect failed"));
  // A file that is not a terminal is refused as a serial device.
  LineProtocolRobot serial(make_serial_transport("/dev/null"), test_limits(), fast_timeouts());
  REQUIRE(require_robot_error([&] { serial.state(); }).code() == ErrorCode::Config);
}

TEST_CASE("line protocol robot: a controller watchdog ends an idle session and the client reconnects", "[robot][link][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  auto options = ServedController::default_options();
  options.watchdog_s = 0.1;
  ServedController served(link, options);
  auto robot = served.client();
  REQUIRE(robot->move_by(step_x(0.01)).sequence == 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // silent past the watchdog
  REQUIRE(robot->move_by(step_x(0.01)).sequence == 2);          // a fresh session, transparently
  REQUIRE(robot->sessions_opened() == 2);
  REQUIRE(served.controller.executed_motions().size() == 2);
}

TEST_CASE("controller: a second motion while moving is BUSY, and STOP cancels the running one", "[robot][link]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  auto options = ServedController::default_options();
  options.motion_duration_s = 0.3;
  ServedController served(link, options);
  auto transport = link == Link::Tcp ? make_tcp_transport(served.connection) : make_serial_transport(served.connection);
  LineChannel channel(transport->open(deadline_after(0.5)), "raw");
  auto send = [&](const protocol::Message& m) { channel.write(protocol::encode(m), deadline_after(0.5)); };
  auto next = [&](const char* skip_verb = "BEAT") {
    for (;;) {
      const auto line = channel.read_line(deadline_after(0.5));
      REQUIRE(line.has_value());
      auto m = protocol::decode(*line);
      if (m.verb != skip_verb) return m;
    }
  };
  // CRLF line ends are accepted as well.
  std::string hello = protocol::encode({"HELLO", 1, {"VISATEC-ROBOT", "1"}});
  hello.insert(hello.size() - 1, "\r");
  channel.write(hello, deadline_after(0.5));
  REQUIRE(next().verb == "WELCOME");
  send({"MOVE_BY", 2, {"0.05", "0", "0", "0", "0", "0"}});
  REQUIRE(next().verb == "ACK");
  send({"MOVE_BY", 3, {"0.05", "0", "0", "0", "0", "0"}});
  const auto busy = next();
  REQUIRE(busy.verb == "ERR");
  REQUIRE(busy.id == 3);
  REQUIRE(busy.fields[0] == "BUSY");
  send({"STATE", 4, {}});
  const auto moving = next();
  REQUIRE(moving.verb == "STATE");
  REQUIRE(moving.fields[1] == "1");  // moving
  send({"STOP", 5, {}});
  const auto cancelled = next();
  REQUIRE(cancelled.verb == "ERR");
  REQUIRE(cancelled.id == 2);
  REQUIRE(cancelled.fields[0] == "STOPPED");
  const auto stopped = next();
  REQUIRE(stopped.verb == "STOPPED");
  REQUIRE(stopped.fields[0] == "0");  // nothing executed
  REQUIRE(protocol::parse_pose(stopped, 1).to_array() == test_start().to_array());
  REQUIRE(served.controller.executed_motions().empty());
}

TEST_CASE("controller: the watchdog does not fire while the client waits for a long motion", "[robot][link]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  auto options = ServedController::default_options();
  options.watchdog_s = 0.15;
  options.motion_duration_s = 0.4;  // the client is silent for longer than the watchdog
  ServedController served(link, options);
  auto robot = served.client();
  REQUIRE(robot->move_by(step_x(0.02)).sequence == 1);
  REQUIRE(robot->move_by(step_x(0.02)).sequence == 2);
  REQUIRE(robot->sessions_opened() == 1);
}
