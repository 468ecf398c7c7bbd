#include "visatec/engine/registry.hpp"
#include "visatec/nodes/robot_nodes.hpp"

#include "robot_nodes.hpp"

namespace visatec {
void register_robot_nodes(Registry& registry) { add_robot_node(registry); }
}  // namespace visatec
