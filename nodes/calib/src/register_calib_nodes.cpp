#include "visatec/engine/registry.hpp"
#include "visatec/nodes/calib_nodes.hpp"

#include "calib_camera_node.hpp"
#include "calib_hand_eye_node.hpp"

namespace visatec {
void register_calib_nodes(Registry& registry) {
  registry.add<CalibCameraNode>();
  registry.add<CalibHandEyeNode>();
}
}  // namespace visatec
