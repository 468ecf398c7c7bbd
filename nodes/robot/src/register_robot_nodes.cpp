#include "visatec/engine/registry.hpp"
#include "visatec/nodes/robot_nodes.hpp"

namespace visatec {
void register_robot_nodes(Registry& /*registry*/) {}
}  // namespace visatec
