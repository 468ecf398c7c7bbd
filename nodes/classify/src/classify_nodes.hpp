#pragma once
// The classify area's node registrations, called by register_classify_nodes.
namespace visatec {
class Registry;
void add_train_node(Registry& registry);
void add_predict_node(Registry& registry);
}  // namespace visatec
