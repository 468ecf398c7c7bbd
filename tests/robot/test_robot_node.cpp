#include <catch2/catch.hpp>

#include "robot_test_support.hpp"
#include "support/validate_graph.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/robot/robot_nodes.hpp"

using namespace visatec;
using namespace visatec::robot::testing;
using visatec::testing::NodeHarness;

namespace {

// Hold, every tick.
class HoldNode : public Node {
 public:
  static constexpr Output<RobotCommand> kCommand{"command", "hold"};
  static NodeSpec spec() { return NodeSpec("test.Hold", "hold, every tick").ports(kCommand); }
  void process(ProcessContext& context) override { kCommand.send(context, RobotCommand::hold()); }
};

std::map<std::string, ParamValue> sim_params() {
  return {{"start_pose", std::vector<double>{0, 0, 0.45, 0, 0, 0}},
          {"workspace_min", std::vector<double>{-0.5, -0.5, 0.1}},
          {"workspace_max", std::vector<double>{0.5, 0.5, 0.8}},
          {"max_step_translation", 0.1},
          {"max_step_rotation", 0.3}};
}

}  // namespace

TEST_CASE("robot.Robot: holds, moves and reports the state every tick (sim)", "[robot][node]") {
  Registry registry;
  register_robot_nodes(registry);
  NodeHarness node(registry, "robot.Robot", sim_params());
  node.set_input("command", RobotCommand::hold());  // the feedback seed at tick 0
  node.process();
  REQUIRE(node.output<RobotState>("state").wMt.to_array() == test_start().to_array());
  REQUIRE(node.output<RobotState>("state").sequence == 0);

  node.set_input("command", RobotCommand::move_by(step_x(0.05)));
  node.process();
  const auto& moved = node.output<RobotState>("state");
  REQUIRE(moved.wMt.translation.x() == Approx(0.05));
  REQUIRE(moved.sequence == 1);
  REQUIRE_FALSE(moved.last_command_rejected);
  REQUIRE_FALSE(moved.moving);
}

TEST_CASE("robot.Robot: a rejected command is reported in the state and the robot holds", "[robot][node][limits]") {
  Registry registry;
  register_robot_nodes(registry);
  NodeHarness node(registry, "robot.Robot", sim_params());
  node.set_input("command", RobotCommand::move_to(Pose::from_array({0, 0, 0.95, 0, 0, 0})));
  node.process();
  const auto& state = node.output<RobotState>("state");
  REQUIRE(state.last_command_rejected);
  REQUIRE_THAT(state.message, Catch::Contains("outside the workspace"));
  REQUIRE(state.wMt.to_array() == test_start().to_array());
  REQUIRE(state.sequence == 0);
  // The next good command clears the flag.
  node.set_input("command", RobotCommand::move_by(step_x(0.01)));
  node.process();
  REQUIRE_FALSE(node.output<RobotState>("state").last_command_rejected);
  REQUIRE(node.output<RobotState>("state").message.empty());
}

TEST_CASE("robot.Robot: on_reject fail makes a rejected command fail the run", "[robot][node][limits]") {
  Registry registry;
  register_robot_nodes(registry);
  auto params = sim_params();
  params["on_reject"] = std::string("fail");
  NodeHarness node(registry, "robot.Robot", params);
  node.set_input("command", RobotCommand::move_by(step_x(0.5)));
  REQUIRE_THROWS_WITH(node.process(), Catch::Contains("robot.Robot: move_by failed") && Catch::Contains("translation step"));
}

TEST_CASE("robot.Robot: visatec validate refuses bad parameters at their line", "[robot][node]") {
  Registry registry;
  register_robot_nodes(registry);
  registry.add<HoldNode>();
  // The parameters start on line 7, after six spaces.
  auto validate = [&](const std::string& params) {
    return visatec::test::validate_graph(registry,
                                         "nodes:\n"
                                         "  hold: {type: test.Hold}\n"
                                         "  robot:\n"
                                         "    type: robot.Robot\n"
                                         "    inputs: {command: hold.command}\n"
                                         "    params:\n" +
                                             params);
  };
  const std::string node = "error: node 'robot' (robot.Robot): ";
  CHECK(validate("      backend: sim\n").empty());
  CHECK_THAT(validate("      start_pose: [0, 0, 0.45]\n"),
             Catch::Contains("graph.yaml:7:19: ") && Catch::Contains("start_pose") &&
                 Catch::Contains("needs 6 numbers, got 3"));
  CHECK_THAT(validate("      workspace_min: [0, 0]\n"),
             Catch::Contains("graph.yaml:7:22: ") && Catch::Contains("needs 3 numbers, got 2"));
  CHECK_THAT(validate("      start_pose: [0, 0, 2.0, 0, 0, 0]\n"),
             Catch::Contains("graph.yaml:7:19: " + node + "parameter 'start_pose': ") &&
                 Catch::Contains("tool z = 2 m is outside the workspace"));
  CHECK_THAT(validate("      workspace_min: [0, 0, 0.5]\n"
                      "      workspace_max: [1, 1, 0.4]\n"),
             Catch::Contains("graph.yaml:8:22: " + node +
                             "parameter 'workspace_max': z = 0.4 is below workspace_min z = 0.5"));
  CHECK_THAT(validate("      backend: tcp\n"),
             Catch::Contains("graph.yaml:7:16: " + node + "parameter 'backend': ") &&
                 Catch::Contains("needs a connection (host:port)"));
  CHECK_THAT(validate("      backend: serial\n"),
             Catch::Contains("graph.yaml:7:16: ") && Catch::Contains("needs a connection (a device path)"));
  CHECK_THAT(validate("      backend: tcp\n"
                      "      connection: localhost\n"),
             Catch::Contains("graph.yaml:8:19: " + node + "parameter 'connection': ") &&
                 Catch::Contains("is not host:port"));
  CHECK_THAT(validate("      backend: tcp\n"
                      "      connection: 127.0.0.1:99999\n"),
             Catch::Contains("graph.yaml:8:19: ") && Catch::Contains("port must be 1..65535"));
  CHECK_THAT(validate("      backend: tcp\n"
                      "      connection: robot.local:5000\n"),
             Catch::Contains("graph.yaml:8:19: ") && Catch::Contains("host must be an IPv4 address"));
  CHECK_THAT(validate("      backend: serial\n"
                      "      connection: /nonexistent/ttyUSB0\n"),
             Catch::Contains("graph.yaml:8:19: " + node +
                             "parameter 'connection': serial device '/nonexistent/ttyUSB0' does not exist"));
  CHECK_THAT(validate("      connection: 127.0.0.1:5000\n"),
             Catch::Contains("graph.yaml:7:19: " + node + "parameter 'connection': the sim backend takes no connection"));
  CHECK_THAT(validate("      backend: carrier-pigeon\n"),
             Catch::Contains("graph.yaml:7:16: ") && Catch::Contains("carrier-pigeon"));
  CHECK_THAT(validate("      on_reject: ignore\n"), Catch::Contains("graph.yaml:7:18: ") && Catch::Contains("ignore"));
  // A controller owns its pose: a sim start pose outside the box does not matter to tcp.
  CHECK_THAT(validate("      backend: tcp\n"
                      "      connection: 127.0.0.1:5000\n"
                      "      start_pose: [0, 0, 2.0, 0, 0, 0]\n"),
             !Catch::Contains("error"));
}

TEST_CASE("robot.Robot: the tcp and serial backends drive a controller", "[robot][node][link]") {
  const Link link = GENERATE(Link::Tcp, Link::Pty);
  INFO("link " << to_string(link));
  ServedController served(link);
  Registry registry;
  register_robot_nodes(registry);
  auto params = sim_params();
  params["backend"] = std::string(link == Link::Tcp ? "tcp" : "serial");
  params["connection"] = served.connection;
  params["reply_timeout"] = 0.3;
  NodeHarness node(registry, "robot.Robot", params);
  node.set_input("command", RobotCommand::hold());
  node.process();
  REQUIRE(node.output<RobotState>("state").wMt.to_array() == test_start().to_array());
  node.set_input("command", RobotCommand::move_by(step_x(0.04)));
  node.process();
  REQUIRE(node.output<RobotState>("state").wMt.to_array() == served.controller.state().wMt.to_array());
  REQUIRE(served.controller.executed_motions().size() == 1);
  // A controller-side rejection is reported like a client-side one.
  node.set_input("command", RobotCommand::move_by(step_x(0.2)));
  node.process();
  REQUIRE(node.output<RobotState>("state").last_command_rejected);
  REQUIRE(served.controller.executed_motions().size() == 1);
}

TEST_CASE("robot.Robot: a dead link fails the tick with the link named", "[robot][node][link]") {
  int port = 0;
  {
    robot::SimulatedController probe(ServedController::default_options());
    port = probe.listen_tcp();
  }
  Registry registry;
  register_robot_nodes(registry);
  auto params = sim_params();
  params["backend"] = std::string("tcp");
  params["connection"] = "127.0.0.1:" + std::to_string(port);
  NodeHarness node(registry, "robot.Robot", params);
  node.set_input("command", RobotCommand::hold());
  REQUIRE_THROWS_WITH(node.process(), Catch::Contains("robot.Robot: hold failed") && Catch::Contains("127.0.0.1"));
}

TEST_CASE("robot.Waypoints: one move_to a tick through the list, then the end of the stream", "[robot][node]") {
  Registry registry;
  register_robot_nodes(registry);
  NodeHarness node(registry, "robot.Waypoints",
                   {{"poses", std::vector<double>{0.1, 0, 0.4, 3.14159, 0, 0, -0.1, 0.05, 0.5, 3.0, 0.2, 0.1}}});
  CHECK_FALSE(node.process());
  const auto& first = node.output<RobotCommand>("command");
  CHECK(first.kind == RobotCommand::Kind::MoveAbsolute);
  CHECK(first.target.to_array() == Pose::from_array({0.1, 0, 0.4, 3.14159, 0, 0}).to_array());
  CHECK(node.process());  // the last pose ends the stream
  CHECK(node.output<RobotCommand>("command").target.to_array() ==
        Pose::from_array({-0.1, 0.05, 0.5, 3.0, 0.2, 0.1}).to_array());
}
