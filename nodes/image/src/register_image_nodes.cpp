#include "visatec/engine/registry.hpp"
#include "visatec/nodes/image_nodes.hpp"

namespace visatec {
void register_image_nodes(Registry& /*registry*/) {}
}  // namespace visatec
