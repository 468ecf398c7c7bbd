#include "visatec/engine/registry.hpp"
#include "visatec/nodes/camera_nodes.hpp"

#include "capture_camera_node.hpp"
#include "sim_camera_node.hpp"

namespace visatec {
void register_camera_nodes(Registry& registry) {
  registry.add<SimCameraNode>();
  registry.add<CaptureCameraNode>();
}
}  // namespace visatec
