#pragma once
// Knowledge nodes: knowledge.Train, knowledge.Estimate.
namespace visatec {
class Registry;
void register_knowledge_nodes(Registry& registry);
}  // namespace visatec
