// robot.Robot: executes one RobotCommand per tick and outputs the RobotState.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "robot_nodes.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/robot/line_protocol_robot.hpp"
#include "visatec/robot/make_robot.hpp"

namespace visatec {

namespace {

enum class OnReject { Report, Fail };

struct RobotOptions {
  std::string backend = "sim";
  std::string connection;
  std::array<double, 6> start_pose{0, 0, 0.45, 0, 0, 0};
  std::array<double, 3> workspace_min{-0.5, -0.5, 0.05};
  std::array<double, 3> workspace_max{0.5, 0.5, 1.0};
  double max_step_translation = robot::SafetyLimits{}.max_step_translation;
  double max_step_rotation = robot::SafetyLimits{}.max_step_rotation;
  double connect_timeout = robot::RobotTimeouts{}.connect_s;
  double reply_timeout = robot::RobotTimeouts{}.reply_s;
  double heartbeat_timeout = robot::RobotTimeouts{}.heartbeat_s;
  double motion_timeout = robot::RobotTimeouts{}.motion_s;
  double sim_translation_speed = robot::SimMotionModel{}.translation_speed;
  double sim_rotation_speed = robot::SimMotionModel{}.rotation_speed;
  OnReject on_reject = OnReject::Report;

  robot::SafetyLimits limits() const {
    robot::SafetyLimits l;
    l.workspace_min = {workspace_min[0], workspace_min[1], workspace_min[2]};
    l.workspace_max = {workspace_max[0], workspace_max[1], workspace_max[2]};
    l.max_step_translation = max_step_translation;
    l.max_step_rotation = max_step_rotation;
    return l;
  }

  robot::RobotConfig config() const {
    robot::RobotConfig c;
    c.backend = backend;
    c.connection = connection;
    c.start = Pose::from_array(start_pose);
    c.limits = limits();
    c.timeouts.connect_s = connect_timeout;
    c.timeouts.reply_s = reply_timeout;
    c.timeouts.heartbeat_s = heartbeat_timeout;
    c.timeouts.motion_s = motion_timeout;
    c.sim_motion.translation_speed = sim_translation_speed;
    c.sim_motion.rotation_speed = sim_rotation_speed;
    return c;
  }

  template <class Schema>
  static void describe(Schema& s) {
    s.field("backend", &RobotOptions::backend,
            "sim (in-process virtual robot), tcp or serial (the robot line protocol)")
        .choices({"sim", "tcp", "serial"});
    s.field("connection", &RobotOptions::connection,
            "tcp: host:port (e.g. 127.0.0.1:5000); serial: device path; sim: none");
    s.field("start_pose", &RobotOptions::start_pose,
            "sim: initial wMt [x, y, z, rx, ry, rz] (tcp/serial read the pose from the controller)");
    s.field("workspace_min", &RobotOptions::workspace_min, "lowest allowed tool position [x, y, z], metres");
    s.field("workspace_max", &RobotOptions::workspace_max, "highest allowed tool position [x, y, z], metres");
    s.field("max_step_translation", &RobotOptions::max_step_translation,
            "largest tool translation one command may make, metres")
        .minimum(1e-9);
    s.field("max_step_rotation", &RobotOptions::max_step_rotation,
            "largest tool rotation one command may make, radians")
        .minimum(1e-9);
    s.field("connect_timeout", &RobotOptions::connect_timeout, "seconds to open the link and shake hands")
        .minimum(0.001);
    s.field("reply_timeout", &RobotOptions::reply_timeout, "seconds to wait for an acknowledgement or a state reply")
        .minimum(0.001);
    s.field("heartbeat_timeout", &RobotOptions::heartbeat_timeout, "longest controller silence during a motion, seconds")
        .minimum(0.001);
    s.field("motion_timeout", &RobotOptions::motion_timeout, "seconds a whole motion may take").minimum(0.001);
    s.field("sim_translation_speed", &RobotOptions::sim_translation_speed,
            "sim: tool speed for the modelled motion duration, m/s (0: instantaneous)")
        .minimum(0);
    s.field("sim_rotation_speed", &RobotOptions::sim_rotation_speed,
            "sim: tool angular speed for the modelled duration, rad/s (0: instantaneous)")
        .minimum(0);
    s.field("on_reject", &RobotOptions::on_reject,
            "a command outside the safety limits: report (state.last_command_rejected and message, robot holds) "
            "or fail (the run fails)",
            {{"report", OnReject::Report}, {"fail", OnReject::Fail}});

    s.rule("backend", [](const RobotOptions& o) -> std::string {
      if (o.backend == "sim" || !o.connection.empty()) return "";
      return "robot backend '" + o.backend + "' needs a connection (" +
             (o.backend == "tcp" ? "host:port" : "a device path") + ")";
    });
    s.rule("connection", [](const RobotOptions& o) -> std::string {
      if (o.backend == "sim")
        return o.connection.empty() ? "" : "the sim backend takes no connection (it is for tcp and serial)";
      if (o.backend == "tcp" && !o.connection.empty()) {
        // Parses host:port without opening anything: the link opens on the first command.
        try {
          robot::make_tcp_transport(o.connection);
        } catch (const robot::RobotError& e) {
          return e.what();
        }
      }
      return "";
    });
    s.rule("workspace_max", [](const RobotOptions& o) -> std::string {
      static const char* const axis[] = {"x", "y", "z"};
      for (std::size_t i = 0; i < 3; ++i) {
        if (!std::isfinite(o.workspace_min[i]) || !std::isfinite(o.workspace_max[i]))
          return "the workspace box has a non-finite bound";
        if (o.workspace_min[i] > o.workspace_max[i]) {
          char buffer[160];
          std::snprintf(buffer, sizeof buffer, "%s = %.9g is below workspace_min %s = %.9g", axis[i],
                        o.workspace_max[i], axis[i], o.workspace_min[i]);
          return buffer;
        }
      }
      return "";
    });
    s.rule("start_pose", [](const RobotOptions& o) -> std::string {
      if (o.backend != "sim") return "";
      const robot::SafetyLimits limits = o.limits();
      if (!limits.check_self().empty()) return "";  // reported at the workspace
      const Pose start = Pose::from_array(o.start_pose);
      const std::string why = limits.check_position(start);
      return why.empty() ? "" : start.to_string() + ": " + why;
    });
    s.check([](const RobotOptions& o, OptionsCheck& c) {
      if (o.backend != "serial" || o.connection.empty()) return;
      std::error_code error;
      if (!std::filesystem::exists(o.connection, error))
        c.error("connection", "serial device '" + o.connection + "' does not exist");
    });
  }
};

class RobotNode : public Node {
 public:
  static constexpr Input<RobotCommand> kCommand{"command", "hold, move_to wMt, move_by tMt' (tool frame) or stop"};
  static constexpr Output<RobotState> kState{"state",
                                             "tool pose wMt after the command, sequence, rejection flag and message"};

  static NodeSpec spec() {
    return NodeSpec("robot.Robot",
                    "Moves a robot tool: each tick executes the command (unless hold) and outputs the new state. "
                    "In a servo graph `command` arrives over a feedback edge seeded with hold.")
        .ports(kCommand, kState)
        .options<RobotOptions>();
  }

  void open(const OpenContext& context) override {
    const auto& o = context.options<RobotOptions>();
    fail_on_reject_ = o.on_reject == OnReject::Fail;
    // tcp and serial connect on the first command.
    robot_ = robot::make_robot(o.config());
  }

  void process(ProcessContext& context) override {
    const auto& command = kCommand(context);
    RobotState state;
    try {
      state = robot_->execute(command);
    } catch (const robot::RobotError& e) {
      if (e.code() != robot::ErrorCode::Rejected || fail_on_reject_)
        throw std::runtime_error(std::string("robot.Robot: ") + to_string(command.kind) + " failed: " + e.what());
      // A rejected command never moved the robot: report where it still is.
      spdlog::warn("robot.Robot: {}", e.what());
      state = robot_->state();
      state.last_command_rejected = true;
      state.message = e.what();
    }
    kState.send(context, std::move(state));
  }

  void close() override { robot_.reset(); }

 private:
  std::unique_ptr<robot::Robot> robot_;
  bool fail_on_reject_ = false;
};

}  // namespace

void add_robot_node(Registry& registry) { registry.add<RobotNode>(); }

}  // namespace visatec
