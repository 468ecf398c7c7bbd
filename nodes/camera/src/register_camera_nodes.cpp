#include "visatec/engine/registry.hpp"
#include "visatec/camera/camera_nodes.hpp"

#include "camera_nodes.hpp"

namespace visatec {
void register_camera_nodes(Registry& registry) {
  add_sim_node(registry);
}
}  // namespace visatec
