// Robot backends: the cost of one commanded motion through the in-process sim
// (the baseline), and through the line protocol to an in-process controller
// over loopback TCP and over a pty. The servo loop pays this once per tick.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include "visatec/robot/line_protocol_robot.hpp"
#include "visatec/robot/sim_robot.hpp"
#include "visatec/robot/simulated_controller.hpp"

namespace {

using namespace visatec;
using namespace visatec::robot;

const Pose kStart = Pose::from_array({0, 0, 0.45, 0, 0, 0});
const Pose kForward = Pose::from_array({0.01, 0, 0, 0, 0, 0.01});

void move_back_and_forth(benchmark::State& state, Robot& robot) {
  const Pose back = kForward.inverse();
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot.move_by(kForward));
    benchmark::DoNotOptimize(robot.move_by(back));
  }
  state.SetItemsProcessed(2 * state.iterations());  // motions
}

void BM_RobotMotionSim(benchmark::State& state) {
  SimRobot robot(kStart, SafetyLimits{});
  move_back_and_forth(state, robot);
}
BENCHMARK(BM_RobotMotionSim);

void BM_RobotMotionLink(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  ControllerOptions options;
  options.start = kStart;
  SimulatedController controller(options);
  const bool tcp = state.range(0) == 0;
  std::unique_ptr<Transport> transport;
  if (tcp) {
    transport = make_tcp_transport("127.0.0.1:" + std::to_string(controller.listen_tcp()));
  } else {
    transport = make_serial_transport(controller.open_pty());
  }
  controller.start();
  LineProtocolRobot robot(std::move(transport), SafetyLimits{});
  robot.connect();
  state.SetLabel(tcp ? "tcp" : "pty");
  move_back_and_forth(state, robot);
  controller.stop();
}
BENCHMARK(BM_RobotMotionLink)->Arg(0)->Arg(1)->UseRealTime();

}  // namespace
