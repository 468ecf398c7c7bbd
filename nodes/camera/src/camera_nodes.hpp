#pragma once
// The camera area's node registrations, one a node type.
namespace visatec {
class Registry;
void add_sim_node(Registry& registry);
}  // namespace visatec
