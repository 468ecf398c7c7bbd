#include <functional>
#include <stdexcept>

#include "robot_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/literal.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/robot/robot_nodes.hpp"

namespace visatec {

namespace {

// A robot command as a graph file writes a feedback seed: hold, or
// {move_to: [x, y, z, rx, ry, rz]} (wMt) / {move_by: [...]} (tMt'); the poses
// are read as the engine reads a `pose` literal.
Value robot_command_from_literal(const std::function<Value(const Literal&)>& pose, const Literal& literal) {
  if (literal.is_scalar() && literal.as_string() == "hold") return Value::make(RobotCommand::hold());
  if (const Literal* to = literal.find("move_to")) return Value::make(RobotCommand::move_to(pose(*to).get<Pose>()));
  if (const Literal* by = literal.find("move_by")) return Value::make(RobotCommand::move_by(pose(*by).get<Pose>()));
  throw LiteralError("a robot command is 'hold', {move_to: [6 numbers]} or {move_by: [6 numbers]}");
}

}  // namespace

void register_robot_nodes(Registry& registry) {
  // The engine registers RobotCommand; its YAML form is the robot area's.
  const TypeInfo* pose_type = registry.find_type(TypeName<Pose>::value);
  std::function<Value(const Literal&)> pose = pose_type ? pose_type->from_literal : nullptr;
  if (!pose) throw std::logic_error("register_robot_nodes: the registry has no 'pose' literal parser");
  registry.add_type<RobotCommand>("a robot motion: hold, move_to wMt or move_by tMt'",
                                  [pose](const Literal& literal) { return robot_command_from_literal(pose, literal); });
  add_robot_node(registry);
  add_waypoints_node(registry);
}

}  // namespace visatec
