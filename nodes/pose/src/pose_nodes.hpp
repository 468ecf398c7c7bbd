#pragma once
// The pose area's node registrations, one a node file; register_pose_nodes()
// calls them all.
namespace visatec {
class Registry;
void add_moments_2d_node(Registry& registry);
void add_hypotheses_write_json_node(Registry& registry);
void add_hypotheses_overlay_node(Registry& registry);
void add_log_polar_node(Registry& registry);
void add_two_d_node(Registry& registry);
void add_tensor_node(Registry& registry);
}  // namespace visatec
