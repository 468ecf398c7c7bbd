#pragma once
// Shared pieces of the robot tests: a controller served in-process on a thread
// over TCP or a pty, a client for it, short timeouts, and the check that no
// executed motion ever broke the controller's limits.
#include <catch2/catch.hpp>

#include <chrono>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "visatec/robot/line_protocol_robot.hpp"
#include "visatec/robot/simulated_controller.hpp"

namespace visatec::robot::testing {

inline SafetyLimits test_limits() {
  SafetyLimits limits;
  limits.workspace_min = {-0.5, -0.5, 0.1};
  limits.workspace_max = {0.5, 0.5, 0.8};
  limits.max_step_translation = 0.1;
  limits.max_step_rotation = 0.3;
  return limits;
}

inline Pose test_start() { return Pose::from_array({0.0, 0.0, 0.45, 0.0, 0.0, 0.0}); }

// Short, so a fault ends a test in well under a second.
inline RobotTimeouts fast_timeouts() {
  RobotTimeouts t;
  t.connect_s = 0.5;
  t.reply_s = 0.3;
  t.heartbeat_s = 0.3;
  t.motion_s = 1.0;
  return t;
}

enum class Link { Tcp, Pty };
inline const char* to_string(Link link) { return link == Link::Tcp ? "tcp" : "pty"; }

// A controller serving on its own thread for the lifetime of the object.
struct ServedController {
  explicit ServedController(Link link, ControllerOptions options = default_options()) : controller(std::move(options)) {
    spdlog::set_level(spdlog::level::warn);  // the fault tests' info lines would drown the report
    if (link == Link::Tcp) {
      connection = "127.0.0.1:" + std::to_string(controller.listen_tcp("127.0.0.1", 0));
    } else {
      connection = controller.open_pty();
    }
    this->link = link;
    controller.start();
  }
  ~ServedController() { controller.stop(); }

  static ControllerOptions default_options() {
    ControllerOptions options;
    options.start = test_start();
    options.limits = test_limits();
    options.heartbeat_interval_s = 0.05;
    return options;
  }

  std::unique_ptr<LineProtocolRobot> client(const SafetyLimits& limits = test_limits(),
                                            RobotTimeouts timeouts = fast_timeouts()) const {
    auto transport = link == Link::Tcp ? make_tcp_transport(connection) : make_serial_transport(connection);
    return std::make_unique<LineProtocolRobot>(std::move(transport), limits, timeouts);
  }

  SimulatedController controller;
  std::string connection;
  Link link = Link::Tcp;
};

// Every motion the controller executed stayed inside its limits.
inline void require_log_within_limits(const std::vector<ExecutedMotion>& log, const SafetyLimits& limits) {
  for (const auto& motion : log) {
    INFO("executed motion " << motion.sequence << " to " << motion.to.to_string());
    REQUIRE(limits.check_motion(motion.from, motion.to).empty());
  }
}

// Runs `call` and returns the RobotError it threw; fails the test when it
// threw nothing. The generous time bound is a hang guard, not a speed goal.
template <class Call>
RobotError require_robot_error(Call call, double max_seconds = 5.0) {
  const auto begin = std::chrono::steady_clock::now();
  try {
    call();
  } catch (const RobotError& e) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    INFO("error after " << elapsed << " s: " << e.what());
    CHECK(elapsed < max_seconds);
    return e;
  }
  FAIL("expected a RobotError");
  return RobotError(ErrorCode::Config, "unreachable");
}

inline Pose step_x(double dx) { return Pose::from_array({dx, 0, 0, 0, 0, 0}); }

}  // namespace visatec::robot::testing
