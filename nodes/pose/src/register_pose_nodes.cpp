#include "pose_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/pose/pose_nodes.hpp"

namespace visatec {

void register_pose_nodes(Registry& registry) {
  add_moments_2d_node(registry);
  add_hypotheses_write_json_node(registry);
  add_hypotheses_overlay_node(registry);
  add_log_polar_node(registry);
  add_two_d_node(registry);
  add_tensor_node(registry);
}

}  // namespace visatec
