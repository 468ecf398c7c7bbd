// robot.Robot in a graph: its command arrives over a feedback edge seeded with
// hold, as in the servo loop; a stand-in controller node turns each state into
// the next command.
#include <catch2/catch.hpp>

#include <mutex>

#include "robot_test_support.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/literal.hpp"
#include "visatec/robot/robot_nodes.hpp"

using namespace visatec;
using namespace visatec::robot::testing;

namespace {

std::mutex g_mutex;
std::vector<RobotState> g_states;

// Steps the tool +x by `step` each tick; asks for a 0.5 m step at tick 3, which
// the robot must refuse.
class StepperNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "the robot"};
  static constexpr Output<RobotCommand> kCommand{"command", "the next step"};
  static constexpr Output<RobotState> kSeen{"seen", "the state it stepped from"};
  static NodeSpec spec() { return NodeSpec("test.Stepper", "state -> next command").ports(kState, kCommand, kSeen); }
  void process(ProcessContext& context) override {
    const auto& state = kState(context);
    const double step = context.tick() == 3 ? 0.5 : 0.02;
    kCommand.send(context, RobotCommand::move_by(step_x(step)));
    kSeen.send(context, state);
  }
};

class StateRecordNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "a state to record"};
  static NodeSpec spec() { return NodeSpec("test.StateRecord", "records states").ports(kState); }
  void process(ProcessContext& context) override {
    std::lock_guard lock(g_mutex);
    g_states.push_back(kState(context));
  }
};

}  // namespace

TEST_CASE("robot.Robot in a graph: a feedback loop seeded with hold steps the tool each tick", "[robot][node][graph]") {
  Registry registry;
  register_robot_nodes(registry);
  registry.add<StepperNode>();
  registry.add<StateRecordNode>();
  g_states.clear();
  const LoadResult loaded = load_graph_text(R"(
nodes:
  robot:
    type: robot.Robot
    params: {backend: sim, start_pose: [0, 0, 0.45, 0, 0, 0]}
    inputs:
      command: {from: stepper.command, feedback: true, seed: hold}
  stepper: {type: test.Stepper, inputs: {state: robot.state}}
  record: {type: test.StateRecord, inputs: {state: stepper.seen}}
)",
                                            "robot_loop.yaml", registry);
  INFO(format_diagnostics(loaded.diagnostics));
  REQUIRE(loaded.ok());
  RunOptions options;
  options.threads = 2;
  options.max_ticks = 6;
  const RunReport report = run_graph(*loaded.graph, options);
  INFO(report.error);
  REQUIRE(report.ok);
  REQUIRE(g_states.size() == 6);
  // Tick 0 holds; ticks 1, 2, 3 step 0.02 m; tick 4 gets the refused 0.5 m step; tick 5 steps again.
  const double expected_x[] = {0, 0.02, 0.04, 0.06, 0.06, 0.08};
  for (std::size_t t = 0; t < 6; ++t) {
    INFO("tick " << t);
    CHECK(g_states[t].wMt.translation.x() == Approx(expected_x[t]).margin(1e-12));
    CHECK(g_states[t].last_command_rejected == (t == 4));
  }
}

TEST_CASE("the robot area gives RobotCommand its YAML form: hold, move_to, move_by; the engine alone has none",
          "[robot][node][graph]") {
  Registry bare;
  const TypeInfo* engine_only = bare.find_type("robot_command");
  REQUIRE(engine_only);
  CHECK_FALSE(engine_only->from_literal);

  Registry registry;
  register_robot_nodes(registry);
  const TypeInfo* info = registry.find_type("robot_command");
  REQUIRE(info);
  REQUIRE(info->from_literal);
  CHECK(info->from_literal(Literal::scalar("hold")).get<RobotCommand>().kind == RobotCommand::Kind::Hold);
  const Literal move = Literal::map({{"move_by", Literal::list({Literal::scalar("0.1"), Literal::scalar("0"),
                                                                Literal::scalar("0"), Literal::scalar("0"),
                                                                Literal::scalar("0"), Literal::scalar("0.5")})}});
  const RobotCommand by = info->from_literal(move).get<RobotCommand>();
  CHECK(by.kind == RobotCommand::Kind::MoveRelative);
  CHECK(by.target.to_array()[0] == Approx(0.1));
  CHECK(by.target.to_array()[5] == Approx(0.5));
  CHECK_THROWS_WITH(info->from_literal(Literal::scalar("stop")),
                    Catch::Contains("a robot command is 'hold', {move_to: [6 numbers]} or {move_by: [6 numbers]}"));
}
