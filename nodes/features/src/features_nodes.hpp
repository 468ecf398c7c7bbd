#pragma once
// Registration of each node type of the features area, one per file; the
// area's value types and all of these are added by register_features_nodes().
namespace visatec {
class Registry;
void add_harris_node(Registry& registry);
void add_log_polar_patch_node(Registry& registry);
void add_cartesian_invariants_node(Registry& registry);
void add_structure_multivector_node(Registry& registry);
void add_orientation_tensor_node(Registry& registry);
void add_scene_tensor_2d_node(Registry& registry);
void add_tensor_doublets_node(Registry& registry);
void add_keypoints_write_json_node(Registry& registry);
void add_keypoints_overlay_node(Registry& registry);
}  // namespace visatec
