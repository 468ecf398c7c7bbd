#include <catch2/catch.hpp>

#include <cmath>

#include "robot_test_support.hpp"
#include "visatec/robot/make_robot.hpp"
#include "visatec/robot/sim_robot.hpp"

using namespace visatec;
using namespace visatec::robot;
using namespace visatec::robot::testing;

TEST_CASE("safety limits: workspace box bounds are inclusive and every axis is checked", "[robot][limits]") {
  const SafetyLimits limits = test_limits();
  const Pose start = test_start();
  REQUIRE(limits.check_motion(start, Pose::from_array({0, 0, 0.5, 0, 0, 0})).empty());
  // Exactly on the boundary, reached in one allowed step.
  REQUIRE(limits.check_position(Pose::from_array({0.5, -0.5, 0.8, 0, 0, 0})).empty());
  REQUIRE_THAT(limits.check_position(Pose::from_array({0.5000001, 0, 0.45, 0, 0, 0})), Catch::Contains("tool x"));
  REQUIRE_THAT(limits.check_position(Pose::from_array({0, -0.6, 0.45, 0, 0, 0})), Catch::Contains("tool y"));
  REQUIRE_THAT(limits.check_position(Pose::from_array({0, 0, 0.05, 0, 0, 0})), Catch::Contains("tool z"));
  REQUIRE_THAT(limits.check_position(Pose::from_array({NAN, 0, 0.45, 0, 0, 0})), Catch::Contains("non-finite"));
}

TEST_CASE("safety limits: the step in translation and rotation is bounded per command", "[robot][limits]") {
  const SafetyLimits limits = test_limits();  // 0.1 m, 0.3 rad
  const Pose start = test_start();
  REQUIRE(limits.check_motion(start, start * step_x(0.1)).empty());
  REQUIRE_THAT(limits.check_motion(start, start * step_x(0.1001)), Catch::Contains("translation step"));
  // A rotation about z by 0.29 rad is allowed, by 0.31 rad not; the check uses
  // the relative rotation, so it holds from any starting orientation.
  const Pose tilted = Pose::from_array({0, 0, 0.45, 1.0, 0.5, 0});
  for (const Pose& from : {start, tilted}) {
    REQUIRE(limits.check_motion(from, from * Pose::from_array({0, 0, 0, 0, 0, 0.29})).empty());
    REQUIRE_THAT(limits.check_motion(from, from * Pose::from_array({0, 0, 0, 0, 0, 0.31})), Catch::Contains("rotation step"));
  }
}

TEST_CASE("safety limits: inconsistent limits are a configuration error", "[robot][limits]") {
  SafetyLimits limits = test_limits();
  REQUIRE(limits.check_self().empty());
  limits.workspace_min.x() = 1.0;
  REQUIRE_THAT(limits.check_self(), Catch::Contains("above max"));
  limits = test_limits();
  limits.max_step_rotation = 0;
  REQUIRE_THAT(limits.check_self(), Catch::Contains("rotation"));
  try {
    SimRobot robot(test_start(), limits);
    FAIL("accepted bad limits");
  } catch (const RobotError& e) {
    REQUIRE(e.code() == ErrorCode::Config);
  }
  REQUIRE_THROWS_AS(SimRobot(Pose::from_array({0, 0, 2.0, 0, 0, 0}), test_limits()), RobotError);
}

TEST_CASE("sim robot: move_to reaches the pose and counts the motion", "[robot][sim]") {
  SimRobot robot(test_start(), test_limits());
  const Pose target = Pose::from_array({0.05, -0.02, 0.5, 0.1, 0, 0});
  const RobotState state = robot.move_to(target);
  REQUIRE(state.wMt.to_array() == target.to_array());
  REQUIRE(state.sequence == 1);
  REQUIRE_FALSE(state.last_command_rejected);
  REQUIRE(robot.state().wMt.to_array() == target.to_array());
}

TEST_CASE("sim robot: move_by moves in the tool frame", "[robot][sim]") {
  // The tool is turned 90 degrees about world z: its x axis points along world y.
  const Pose start = Pose::from_array({0.1, 0.1, 0.45, 0, 0, M_PI / 2});
  SimRobot robot(start, test_limits());
  const RobotState state = robot.move_by(step_x(0.05));
  REQUIRE(state.wMt.translation.x() == Approx(0.1).margin(1e-12));
  REQUIRE(state.wMt.translation.y() == Approx(0.15).margin(1e-12));
  REQUIRE(state.wMt.translation.z() == Approx(0.45).margin(1e-12));
  REQUIRE(rotation_distance(state.wMt, start) == Approx(0).margin(1e-12));
  // Property: moving back by the inverse returns to the start.
  const Pose twist = Pose::from_array({0.02, -0.03, 0.01, 0.1, -0.05, 0.2});
  robot.move_by(twist);
  const RobotState back = robot.move_by(twist.inverse());
  REQUIRE(translation_distance(back.wMt, state.wMt) == Approx(0).margin(1e-12));
  REQUIRE(rotation_distance(back.wMt, state.wMt) == Approx(0).margin(1e-12));
  REQUIRE(back.sequence == 3);
}

TEST_CASE("sim robot: a rejected motion throws and never moves", "[robot][sim]") {
  SimRobot robot(test_start(), test_limits());
  try {
    robot.move_by(step_x(0.2));
    FAIL("moved too far");
  } catch (const RobotError& e) {
    REQUIRE(e.code() == ErrorCode::Rejected);
    REQUIRE_THAT(e.what(), Catch::Contains("translation step"));
  }
  REQUIRE_THROWS_AS(robot.move_to(Pose::from_array({0, 0, 0.9, 0, 0, 0})), RobotError);  // above the box, and too far
  REQUIRE(robot.state().wMt.to_array() == test_start().to_array());
  REQUIRE(robot.state().sequence == 0);
  REQUIRE(robot.executed_motions().empty());
}

TEST_CASE("sim robot: execute dispatches every command kind", "[robot][sim]") {
  SimRobot robot(test_start(), test_limits());
  REQUIRE(robot.execute(RobotCommand::hold()).sequence == 0);
  REQUIRE(robot.execute(RobotCommand::move_by(step_x(0.01))).wMt.translation.x() == Approx(0.01));
  REQUIRE(robot.execute(RobotCommand::move_to(test_start())).wMt.translation.x() == Approx(0).margin(1e-15));
  RobotCommand stop;
  stop.kind = RobotCommand::Kind::Stop;
  REQUIRE(robot.execute(stop).sequence == 2);
}

TEST_CASE("sim robot: the modelled motion duration follows the slower of the two speeds", "[robot][sim]") {
  SimMotionModel model;
  model.translation_speed = 0.05;  // m/s
  model.rotation_speed = 0.5;      // rad/s
  RobotTimeouts timeouts;
  timeouts.motion_s = 1.5;
  SimRobot robot(test_start(), test_limits(), model, timeouts);
  robot.move_by(step_x(0.05));  // 1 s of translation
  REQUIRE(robot.simulated_time() == Approx(1.0));
  robot.move_by(Pose::from_array({0.01, 0, 0, 0, 0, 0.25}));  // 0.2 s translation, 0.5 s rotation
  REQUIRE(robot.simulated_time() == Approx(1.5));
  // 0.1 m takes 2 s, over the 1.5 s motion timeout: fails before moving.
  const RobotError e = require_robot_error([&] { robot.move_by(step_x(0.1)); });
  REQUIRE(e.code() == ErrorCode::Timeout);
  REQUIRE(robot.state().sequence == 2);
}

TEST_CASE("make_robot: unknown backends and missing connections are configuration errors", "[robot]") {
  RobotConfig config;
  config.start = test_start();
  config.limits = test_limits();
  REQUIRE(make_robot(config)->state().wMt.to_array() == test_start().to_array());
  config.backend = "ftp";
  REQUIRE_THROWS_WITH(make_robot(config), Catch::Contains("unknown robot backend 'ftp'"));
  config.backend = "tcp";
  REQUIRE_THROWS_WITH(make_robot(config), Catch::Contains("needs a connection"));
  config.connection = "127.0.0.1";
  REQUIRE_THROWS_WITH(make_robot(config), Catch::Contains("host:port"));
  config.connection = "example.org:80";
  REQUIRE_THROWS_WITH(make_robot(config), Catch::Contains("IPv4"));
  config.backend = "serial";
  config.connection = "/nonexistent/tty";
  auto robot = make_robot(config);  // serial opens lazily
  const RobotError e = require_robot_error([&] { robot->state(); });
  REQUIRE(e.code() == ErrorCode::LinkLost);
  REQUIRE_THAT(e.what(), Catch::Contains("/nonexistent/tty"));
}
