#pragma once
// Fusion nodes: fusion.MultiCue.
namespace visatec {
class Registry;
void register_fusion_nodes(Registry& registry);
}  // namespace visatec
