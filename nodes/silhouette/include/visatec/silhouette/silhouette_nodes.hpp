#pragma once
// The node types of the silhouette area (module silhouette.so).
namespace visatec {
class Registry;
void register_silhouette_nodes(Registry& registry);
}  // namespace visatec
