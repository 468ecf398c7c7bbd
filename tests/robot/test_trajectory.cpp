// The same command sequence gives the same trajectory, bit for bit, through the
// in-process sim backend and through the protocol over TCP and a pty (the servo
// pipeline later compares the two).
#include <catch2/catch.hpp>

#include "robot_test_support.hpp"
#include "visatec/robot/sim_robot.hpp"

using namespace visatec;
using namespace visatec::robot;
using namespace visatec::robot::testing;

namespace {

struct Step {
  std::array<double, 6> wMt;
  std::int64_t sequence;
  bool rejected;
};

std::vector<RobotCommand> command_sequence() {
  RobotCommand stop;
  stop.kind = RobotCommand::Kind::Stop;
  return {
      RobotCommand::hold(),
      RobotCommand::move_by(Pose::from_array({0.03, -0.02, 0.01, 0.05, -0.04, 0.2})),
      RobotCommand::move_by(Pose::from_array({0.0, 0.05, -0.02, 0.0, 0.1, 0.0})),
      RobotCommand::move_by(Pose::from_array({0.2, 0.0, 0.0, 0.0, 0.0, 0.0})),  // too far: rejected
      RobotCommand::move_to(Pose::from_array({0.08, 0.05, 0.48, 0.1, 0.0, 0.3})),
      RobotCommand::move_by(Pose::from_array({-0.01, 0.01, 0.0, 0.0, 0.0, -0.25})),
      stop,
      RobotCommand::move_to(Pose::from_array({0.1, 0.05, 0.95, 0.0, 0.0, 0.0})),  // above the box: rejected
      RobotCommand::move_by(Pose::from_array({1.0 / 3.0 * 0.1, 1e-9, -1e-12, 1e-7, 0.0, 0.0})),
      RobotCommand::hold(),
  };
}

std::vector<Step> run(Robot& robot) {
  std::vector<Step> steps;
  for (const auto& command : command_sequence()) {
    bool rejected = false;
    try {
      robot.execute(command);
    } catch (const RobotError& e) {
      REQUIRE(e.code() == ErrorCode::Rejected);
      rejected = true;
    }
    const RobotState state = robot.state();
    steps.push_back({state.wMt.to_array(), state.sequence, rejected});
  }
  return steps;
}

}  // namespace

TEST_CASE("trajectory: sim, tcp and pty backends follow the same poses exactly", "[robot][trajectory]") {
  SimRobot sim(test_start(), test_limits());
  const auto reference = run(sim);
  REQUIRE(reference.back().sequence == 5);
  REQUIRE(reference[3].rejected);
  REQUIRE(reference[7].rejected);

  for (const Link link : {Link::Tcp, Link::Pty}) {
    INFO("link " << to_string(link));
    ServedController served(link);
    auto robot = served.client();
    const auto steps = run(*robot);
    REQUIRE(steps.size() == reference.size());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      INFO("step " << i);
      REQUIRE(steps[i].wMt == reference[i].wMt);
      REQUIRE(steps[i].sequence == reference[i].sequence);
      REQUIRE(steps[i].rejected == reference[i].rejected);
    }
    // And the controller's executed log is the sim's.
    const auto log = served.controller.executed_motions();
    REQUIRE(log.size() == sim.executed_motions().size());
    for (std::size_t i = 0; i < log.size(); ++i) REQUIRE(log[i].to.to_array() == sim.executed_motions()[i].to.to_array());
  }
}
