#include "visatec/engine/registry.hpp"
#include "visatec/nodes/robot_nodes.hpp"
#include "robot_node.hpp"

namespace visatec {
void register_robot_nodes(Registry& registry) { registry.add<RobotNode>(); }
}  // namespace visatec
