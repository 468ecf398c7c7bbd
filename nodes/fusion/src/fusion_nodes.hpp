#pragma once
// The node types of the fusion area, one per file.
namespace visatec {
class Registry;
void add_fusion_multi_cue_node(Registry& registry);
}  // namespace visatec
