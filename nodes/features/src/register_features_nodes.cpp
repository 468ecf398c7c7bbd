#include "features_nodes.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/features/log_polar_patch.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"

namespace visatec {

void register_features_nodes(Registry& registry) {
  registry.add_type<features::LogPolarPatches>(
      "log-polar patches: the grid, and per keypoint the samples, complex spectrum and magnitude descriptor");
  registry.add_type<features::SceneTensorFeatures>(
      "scene-tensor features: crossing, peak, rank measure and two line segments each");
  registry.add_type<features::TensorDoublets>(
      "tensor doublets: feature pairs with alpha1, alpha2, beta1, beta2, gamma, phi");
  add_harris_node(registry);
  add_log_polar_patch_node(registry);
  add_cartesian_invariants_node(registry);
  add_structure_multivector_node(registry);
  add_orientation_tensor_node(registry);
  add_scene_tensor_2d_node(registry);
  add_tensor_doublets_node(registry);
  add_keypoints_write_json_node(registry);
  add_keypoints_overlay_node(registry);
}

}  // namespace visatec
