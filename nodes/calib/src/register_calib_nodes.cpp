#include "visatec/engine/registry.hpp"
#include "visatec/nodes/calib_nodes.hpp"

namespace visatec {
void register_calib_nodes(Registry& /*registry*/) {}
}  // namespace visatec
