#include "visatec/silhouette/silhouette_nodes.hpp"

#include "visatec/engine/registry.hpp"

namespace visatec {

void add_silhouette_pose_node(Registry& registry);

void register_silhouette_nodes(Registry& registry) { add_silhouette_pose_node(registry); }

}  // namespace visatec
