#include "robot_node.hpp"

#include <spdlog/spdlog.h>

#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/robot/make_robot.hpp"

namespace visatec {

namespace {

std::vector<double> checked_list(const Params& params, const char* name, std::size_t size) {
  const auto& values = params.get_float_list(name);
  if (values.size() != size)
    throw ParamError("robot.Robot: parameter '" + std::string(name) + "' needs " + std::to_string(size) + " numbers, got " +
                     std::to_string(values.size()));
  return values;
}

}  // namespace

NodeSpec RobotNode::spec() {
  return NodeSpec("robot.Robot",
                  "Moves a robot tool: each tick executes the command (unless hold) and outputs the new state. "
                  "In a servo graph `command` arrives over a feedback edge seeded with hold.")
      .input<RobotCommand>("command", "hold, move_to wMt, move_by tMt' (tool frame) or stop")
      .output<RobotState>("state", "tool pose wMt after the command, sequence, rejection flag and message")
      .param("backend", "sim", "sim (in-process virtual robot), tcp or serial (the robot line protocol)")
      .choices({"sim", "tcp", "serial"})
      .param("connection", "", "tcp: host:port (e.g. 127.0.0.1:5000); serial: device path; sim: unused")
      .param("start_pose", std::vector<double>{0, 0, 0.45, 0, 0, 0},
             "sim: initial wMt [x, y, z, rx, ry, rz] (tcp/serial read the pose from the controller)")
      .param("workspace_min", std::vector<double>{-0.5, -0.5, 0.05}, "lowest allowed tool position [x, y, z], metres")
      .param("workspace_max", std::vector<double>{0.5, 0.5, 1.0}, "highest allowed tool position [x, y, z], metres")
      .param("max_step_translation", 0.1, "largest tool translation one command may make, metres")
      .minimum(1e-9)
      .param("max_step_rotation", 0.35, "largest tool rotation one command may make, radians")
      .minimum(1e-9)
      .param("connect_timeout", 1.0, "seconds to open the link and shake hands")
      .minimum(0.001)
      .param("reply_timeout", 1.0, "seconds to wait for an acknowledgement or a state reply")
      .minimum(0.001)
      .param("heartbeat_timeout", 1.0, "longest controller silence during a motion, seconds")
      .minimum(0.001)
      .param("motion_timeout", 5.0, "seconds a whole motion may take")
      .minimum(0.001)
      .param("sim_translation_speed", 0.0, "sim: tool speed for the modelled motion duration, m/s (0: instantaneous)")
      .minimum(0)
      .param("sim_rotation_speed", 0.0, "sim: tool angular speed for the modelled duration, rad/s (0: instantaneous)")
      .minimum(0)
      .param("on_reject", "report",
             "a command outside the safety limits: report (state.last_command_rejected and message, robot holds) "
             "or fail (the run fails)")
      .choices({"report", "fail"});
}

void RobotNode::open(const OpenContext& context) {
  const Params& p = context.params();
  robot::RobotConfig config;
  config.backend = p.get_string("backend");
  config.connection = p.get_string("connection");
  const auto start = checked_list(p, "start_pose", 6);
  config.start = Pose::from_array({start[0], start[1], start[2], start[3], start[4], start[5]});
  const auto low = checked_list(p, "workspace_min", 3);
  const auto high = checked_list(p, "workspace_max", 3);
  config.limits.workspace_min = {low[0], low[1], low[2]};
  config.limits.workspace_max = {high[0], high[1], high[2]};
  config.limits.max_step_translation = p.get_float("max_step_translation");
  config.limits.max_step_rotation = p.get_float("max_step_rotation");
  config.timeouts.connect_s = p.get_float("connect_timeout");
  config.timeouts.reply_s = p.get_float("reply_timeout");
  config.timeouts.heartbeat_s = p.get_float("heartbeat_timeout");
  config.timeouts.motion_s = p.get_float("motion_timeout");
  config.sim_motion.translation_speed = p.get_float("sim_translation_speed");
  config.sim_motion.rotation_speed = p.get_float("sim_rotation_speed");
  fail_on_reject_ = p.get_string("on_reject") == "fail";
  try {
    robot_ = robot::make_robot(config);
  } catch (const robot::RobotError& e) {
    throw ParamError("robot.Robot '" + context.node_id() + "': " + e.what());
  }
}

void RobotNode::process(ProcessContext& context) {
  const auto& command = context.input<RobotCommand>("command");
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
  context.output("state", std::move(state));
}

void RobotNode::close() { robot_.reset(); }

}  // namespace visatec
