#pragma once
// The node types of the knowledge area, one per file.
namespace visatec {
class Registry;
void add_knowledge_train_node(Registry& registry);
void add_knowledge_estimate_node(Registry& registry);
}  // namespace visatec
