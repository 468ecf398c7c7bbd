// Every injected controller fault, over TCP and over a pty: the client ends in
// a clear error or recovers within its timeouts, and the controller never
// executes a motion outside its limits.
#include <catch2/catch.hpp>

#include <thread>

#include "robot_test_support.hpp"

using namespace visatec;
using namespace visatec::robot;
using namespace visatec::robot::testing;

namespace {

// HELLO, STATE (the session's), STATE (first_good_move's) and the first MOVE
// pass; the fault hits the second MOVE. A recovered session gets as many.
constexpr int kGoodMessages = 4;

ControllerOptions with_faults(ControllerFaults faults) {
  auto options = ServedController::default_options();
  faults.after_messages = kGoodMessages;
  options.faults = faults;
  return options;
}

RobotTimeouts recovery_timeouts() {
  RobotTimeouts t = fast_timeouts();
  t.connect_s = 1.0;  // room for a controller still busy with the faulted request
  return t;
}

// After a failed call: the next calls open a new session that agrees with the
// controller, and moves work again.
void require_recovery(LineProtocolRobot& robot, ServedController& served) {
  const RobotState state = robot.state();
  REQUIRE(state.wMt.to_array() == served.controller.state().wMt.to_array());
  REQUIRE(state.sequence == served.controller.state().sequence);
  const RobotState moved = robot.move_by(step_x(0.01));
  REQUIRE(moved.sequence == state.sequence + 1);
  REQUIRE(robot.sessions_opened() == 2);
}

// The calls before the faults arm.
void first_good_move(LineProtocolRobot& robot) {
  REQUIRE(robot.state().sequence == 0);
  REQUIRE(robot.move_by(step_x(0.02)).sequence == 1);
}

}  // namespace

TEST_CASE("fault drop: the link dies on a request, the client errors, then reconnects", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.drop_link = true;
  ServedController served(link, with_faults(faults));
  auto robot = served.client(test_limits(), recovery_timeouts());
  first_good_move(*robot);
  const RobotError e = require_robot_error([&] { robot->move_by(step_x(0.02)); });
  // TCP sees the close; a pty cannot hang up, so the client sees silence.
  REQUIRE(e.code() == (link == Link::Tcp ? ErrorCode::LinkLost : ErrorCode::Timeout));
  REQUIRE_THAT(e.what(), Catch::Contains(link == Link::Tcp ? "closed the link" : "no acknowledgement"));
  REQUIRE(served.controller.executed_motions().size() == 1);  // the dropped request never ran
  require_recovery(*robot, served);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("fault split: frames cut into 1-3 byte pieces are reassembled", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.split_frames = true;
  auto options = with_faults(faults);
  options.faults.after_messages = 0;  // split everything, the handshake included
  ServedController served(link, options);
  auto robot = served.client();
  Pose expected = test_start();
  for (int i = 0; i < 5; ++i) {
    const Pose step = Pose::from_array({0.01, -0.02, 0.005, 0.01, 0.02, -0.03});
    expected = expected * step;
    REQUIRE(robot->move_by(step).wMt.to_array() == expected.to_array());
  }
  REQUIRE(robot->state().sequence == 5);
  REQUIRE(robot->sessions_opened() == 1);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("fault garbage: a garbage frame is a protocol error, then the client reconnects", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.garbage = true;
  ServedController served(link, with_faults(faults));
  auto robot = served.client(test_limits(), recovery_timeouts());
  first_good_move(*robot);
  const RobotError e = require_robot_error([&] { robot->move_by(step_x(0.02)); });
  REQUIRE(e.code() == ErrorCode::Protocol);
  REQUIRE_THAT(e.what(), Catch::Contains("garbled message") && Catch::Contains(served.connection));
  require_recovery(*robot, served);  // whether the garbled request ran, the new session knows
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("fault slow: a reply later than the timeout is a timeout error, then the client reconnects", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.slow_reply_s = 0.45;  // over the 0.3 s reply timeout
  ServedController served(link, with_faults(faults));
  auto robot = served.client(test_limits(), recovery_timeouts());
  first_good_move(*robot);
  const RobotError e = require_robot_error([&] { robot->move_by(step_x(0.02)); });
  REQUIRE(e.code() == ErrorCode::Timeout);
  REQUIRE_THAT(e.what(), Catch::Contains("acknowledgement"));
  require_recovery(*robot, served);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("fault slow: a reply slower than usual but within the timeout is fine", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.slow_reply_s = 0.1;
  ServedController served(link, with_faults(faults));
  auto robot = served.client();
  for (int i = 1; i <= 3; ++i) REQUIRE(robot->move_by(step_x(0.01)).sequence == i);
  REQUIRE(robot->sessions_opened() == 1);
}

TEST_CASE("fault miss-heartbeat: a silent controller during a motion is a watchdog timeout and the motion is stopped",
          "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.miss_heartbeat = true;
  auto options = with_faults(faults);
  options.motion_duration_s = 0.5;  // longer than the 0.3 s heartbeat timeout
  ServedController served(link, options);
  auto robot = served.client(test_limits(), recovery_timeouts());
  first_good_move(*robot);  // BEATs still flow here
  const RobotError e = require_robot_error([&] { robot->move_by(step_x(0.02)); });
  REQUIRE(e.code() == ErrorCode::Timeout);
  REQUIRE_THAT(e.what(), Catch::Contains("no heartbeat"));
  // The client sent STOP before giving up: the motion never completes.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  REQUIRE(served.controller.executed_motions().size() == 1);
  require_recovery(*robot, served);
  REQUIRE(served.controller.executed_motions().size() == 2);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("fault miss-heartbeat: an unanswered PING is a timeout", "[robot][faults]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.miss_heartbeat = true;
  auto options = with_faults(faults);
  options.faults.after_messages = 2;  // HELLO and STATE pass
  ServedController served(link, options);
  auto robot = served.client();
  robot->connect();
  const RobotError e = require_robot_error([&] { robot->ping(); });
  REQUIRE(e.code() == ErrorCode::Timeout);
  REQUIRE_THAT(e.what(), Catch::Contains("PONG"));
}

TEST_CASE("faults: with every fault on at once no motion outside the limits ever executes", "[robot][faults][limits]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.split_frames = true;
  faults.garbage = true;
  faults.drop_link = true;
  auto options = with_faults(faults);
  options.faults.after_messages = 5;  // HELLO, STATE, two good moves and a rejected one
  ServedController served(link, options);
  // A client that would happily send bad motions: only the controller guards.
  SafetyLimits loose;
  loose.workspace_min = {-10, -10, -10};
  loose.workspace_max = {10, 10, 10};
  loose.max_step_translation = 5;
  loose.max_step_rotation = 3;
  auto robot = served.client(loose, recovery_timeouts());
  int rejected = 0, failed = 0, done = 0;
  for (int i = 0; i < 12; ++i) {
    const Pose step = (i % 3 == 2) ? step_x(0.4) : step_x(i % 2 ? 0.03 : -0.03);  // every third one too far
    try {
      robot->move_by(step);
      ++done;
    } catch (const RobotError& e) {
      if (e.code() == ErrorCode::Rejected) {
        ++rejected;
      } else {
        ++failed;
      }
    }
  }
  INFO("done " << done << " rejected " << rejected << " failed " << failed);
  CHECK(done > 0);
  CHECK(rejected > 0);
  CHECK(failed > 0);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("random faults: a seed draws one fault for some requests; every call ends done or in a clear error",
          "[robot][faults][random]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ControllerFaults faults;
  faults.drop_link = true;
  faults.split_frames = true;
  faults.garbage = true;
  faults.slow_reply_s = 0.05;  // within the reply timeout: transparent
  faults.miss_heartbeat = true;
  faults.probability = 0.3;
  faults.seed = 7;
  auto options = with_faults(faults);
  options.faults.after_messages = 2;
  options.motion_duration_s = 0.05;
  ServedController served(link, options);
  auto robot = served.client(test_limits(), recovery_timeouts());
  int done = 0, failed = 0;
  for (int i = 0; i < 20; ++i) {
    const auto begin = std::chrono::steady_clock::now();
    try {
      robot->move_by(step_x(i % 2 ? 0.01 : -0.01));
      ++done;
    } catch (const RobotError& e) {
      ++failed;
      INFO(e.what());
      CHECK((e.code() == ErrorCode::LinkLost || e.code() == ErrorCode::Timeout || e.code() == ErrorCode::Protocol));
      CHECK_THAT(e.what(), Catch::Contains(served.connection));
    }
    // Within the client's timeouts: connect, a reply, a heartbeat and the motion at most.
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() < 3.0);
  }
  INFO("done " << done << " failed " << failed << " injected " << served.controller.injected_faults());
  CHECK(done > 0);
  CHECK(failed > 0);
  CHECK(served.controller.injected_faults() > 0);
  CHECK(served.controller.injected_faults() < 20);
  require_log_within_limits(served.controller.executed_motions(), test_limits());
}

TEST_CASE("random faults: probability 0 injects none; a probability outside 0..1 is refused", "[robot][faults][random]") {
  ControllerFaults faults;
  faults.drop_link = true;
  faults.probability = 0;
  ServedController served(Link::Tcp, with_faults(faults));
  auto robot = served.client();
  for (int i = 1; i <= 8; ++i) REQUIRE(robot->move_by(step_x(0.01)).sequence == i);
  REQUIRE(served.controller.injected_faults() == 0);
  REQUIRE(robot->sessions_opened() == 1);
  auto options = ServedController::default_options();
  options.faults.probability = 1.5;
  REQUIRE_THROWS_WITH(SimulatedController(options), Catch::Contains("fault probability must lie in 0..1"));
}
