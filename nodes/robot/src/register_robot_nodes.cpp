#include <array>

#include "robot_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/literal.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/robot/robot_nodes.hpp"

namespace visatec {

namespace {

Pose pose_literal(const Literal& literal) {
  if (literal.as_list().size() != 6) throw LiteralError("a pose needs 6 numbers [x, y, z, rx, ry, rz]");
  const auto v = literal.as_doubles();
  return Pose::from_array({v[0], v[1], v[2], v[3], v[4], v[5]});
}

// A robot command as a graph file writes a feedback seed: hold, or
// {move_to: [x, y, z, rx, ry, rz]} (wMt) / {move_by: [...]} (tMt').
Value robot_command_from_literal(const Literal& literal) {
  if (literal.is_scalar() && literal.as_string() == "hold") return Value::make(RobotCommand::hold());
  if (const Literal* to = literal.find("move_to")) return Value::make(RobotCommand::move_to(pose_literal(*to)));
  if (const Literal* by = literal.find("move_by")) return Value::make(RobotCommand::move_by(pose_literal(*by)));
  throw LiteralError("a robot command is 'hold', {move_to: [6 numbers]} or {move_by: [6 numbers]}");
}

}  // namespace

void register_robot_nodes(Registry& registry) {
  // The engine registers RobotCommand; its YAML form is the robot area's.
  registry.add_type<RobotCommand>("a robot motion: hold, move_to wMt or move_by tMt'", robot_command_from_literal);
  add_robot_node(registry);
}

}  // namespace visatec
