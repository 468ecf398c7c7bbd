#include "visatec/engine/registry.hpp"
#include "visatec/calib/calib_nodes.hpp"

#include "calib_nodes.hpp"

namespace visatec {
void register_calib_nodes(Registry& registry) {
  add_camera_node(registry);
  add_hand_eye_node(registry);
}
}  // namespace visatec
