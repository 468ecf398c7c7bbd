// `visatec robotd`: the simulated robot controller (visatec::robot::SimulatedController)
// serving the robot line protocol on loopback TCP or on a pseudo-terminal.
#include <signal.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visatec/robot/simulated_controller.hpp"

namespace visatec::cli {

namespace {

struct RobotdOptions {
  bool pty = false;
  std::string host = "127.0.0.1";
  int port = 0;
  std::vector<double> start{0, 0, 0.45, 0, 0, 0};
  std::vector<double> workspace_min{-0.5, -0.5, 0.05};
  std::vector<double> workspace_max{0.5, 0.5, 1.0};
  double max_step_translation = 0.1;
  double max_step_rotation = 0.35;
  double motion_time = 0;
  double heartbeat = 0.1;
  double watchdog = 0;
  std::vector<std::string> faults;
  int fault_after = 0;
  double slow_reply = 0.5;
  double fault_probability = 1;
  std::uint64_t fault_seed = 1;
  bool quiet = false;
};

int run_robotd(const RobotdOptions& o) {
  // stdout carries the machine-readable lines (address, executed motions); logs go to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_mt("robotd"));
  robot::ControllerOptions options;
  options.start = Pose::from_array({o.start[0], o.start[1], o.start[2], o.start[3], o.start[4], o.start[5]});
  options.limits.workspace_min = {o.workspace_min[0], o.workspace_min[1], o.workspace_min[2]};
  options.limits.workspace_max = {o.workspace_max[0], o.workspace_max[1], o.workspace_max[2]};
  options.limits.max_step_translation = o.max_step_translation;
  options.limits.max_step_rotation = o.max_step_rotation;
  options.motion_duration_s = o.motion_time;
  options.heartbeat_interval_s = o.heartbeat;
  options.watchdog_s = o.watchdog;
  options.faults.after_messages = o.fault_after;
  options.faults.probability = o.fault_probability;
  options.faults.seed = o.fault_seed;
  for (const auto& fault : o.faults) {
    if (fault == "drop") options.faults.drop_link = true;
    if (fault == "split") options.faults.split_frames = true;
    if (fault == "garbage") options.faults.garbage = true;
    if (fault == "slow") options.faults.slow_reply_s = o.slow_reply;
    if (fault == "miss-heartbeat") options.faults.miss_heartbeat = true;
  }
  if (!o.quiet)
    options.on_executed = [](const robot::ExecutedMotion& motion) {
      const auto v = motion.to.to_array();
      std::printf("executed %lld %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(motion.sequence), v[0],
                  v[1], v[2], v[3], v[4], v[5]);
      std::fflush(stdout);
    };

  std::unique_ptr<robot::SimulatedController> controller;
  try {
    controller = std::make_unique<robot::SimulatedController>(options);
  } catch (const robot::RobotError& e) {
    std::cerr << "visatec robotd: " << e.what() << "\n";
    return 2;
  }
  // Block the stop signals before any thread starts, then wait for one here.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  try {
    if (o.pty) {
      const std::string path = controller->open_pty();
      std::printf("robotd listening pty %s\n", path.c_str());
    } else {
      const int port = controller->listen_tcp(o.host, o.port);
      std::printf("robotd listening tcp %s:%d\n", o.host.c_str(), port);
    }
    std::fflush(stdout);
  } catch (const robot::RobotError& e) {
    std::cerr << "visatec robotd: " << e.what() << "\n";
    return e.code() == robot::ErrorCode::Config ? 2 : 1;
  }
  controller->start();
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  spdlog::info("robotd: signal {}, stopping", signal_number);
  controller->stop();
  return 0;
}

}  // namespace

void add_robot_commands(CLI::App& app, CommandResult& result) {
  auto options = std::make_shared<RobotdOptions>();
  CLI::App* robotd = app.add_subcommand(
      "robotd",
      "Simulated robot controller: serves the robot line protocol (robot/PROTOCOL.md) on loopback TCP or a "
      "pseudo-terminal, moves a virtual tool under its own safety limits and injects link faults for tests. "
      "Prints 'robotd listening tcp HOST:PORT' or 'robotd listening pty PATH', then 'executed SEQ x y z rx ry rz' "
      "per motion. Stops on SIGINT or SIGTERM.");
  robotd->add_flag("--pty", options->pty, "serve on a pseudo-terminal instead of TCP (prints the slave device path)");
  robotd->add_option("--host", options->host, "IPv4 address to listen on")->capture_default_str();
  robotd->add_option("--port", options->port, "TCP port; 0 picks a free one")->check(CLI::Range(0, 65535))->capture_default_str();
  robotd->add_option("--start", options->start, "start pose x y z rx ry rz (metres, rotation vector)")->expected(6)->delimiter(',');
  robotd->add_option("--workspace-min", options->workspace_min, "lowest tool position x y z")->expected(3)->delimiter(',');
  robotd->add_option("--workspace-max", options->workspace_max, "highest tool position x y z")->expected(3)->delimiter(',');
  robotd->add_option("--max-step-translation", options->max_step_translation, "metres per command")->capture_default_str();
  robotd->add_option("--max-step-rotation", options->max_step_rotation, "radians per command")->capture_default_str();
  robotd->add_option("--motion-time", options->motion_time, "seconds every motion takes")->check(CLI::NonNegativeNumber);
  robotd->add_option("--heartbeat", options->heartbeat, "seconds between BEATs during a motion")
      ->check(CLI::PositiveNumber)->capture_default_str();
  robotd->add_option("--watchdog", options->watchdog, "end a session silent this many seconds; 0: never")
      ->check(CLI::NonNegativeNumber);
  robotd->add_option("--fault", options->faults, "inject a fault: drop, split, garbage, slow, miss-heartbeat (repeatable)")
      ->check(CLI::IsMember({"drop", "split", "garbage", "slow", "miss-heartbeat"}));
  robotd->add_option("--fault-after", options->fault_after, "messages per session before the faults start")
      ->check(CLI::NonNegativeNumber);
  robotd->add_option("--slow-reply", options->slow_reply, "seconds of delay for --fault slow")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  robotd->add_option("--fault-probability", options->fault_probability,
                     "below 1: each request gets one of the --fault kinds, picked at random, with this probability")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  robotd->add_option("--fault-seed", options->fault_seed, "seed of the random faults (--fault-probability)")
      ->capture_default_str();
  robotd->add_flag("--quiet", options->quiet, "do not print executed motions");
  robotd->callback([options, &result] { result.exit_code = run_robotd(*options); });
}

}  // namespace visatec::cli
