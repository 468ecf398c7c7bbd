#pragma once
// The servo area's node registrations, one a node type.
namespace visatec {
class Registry;
void add_search_and_center_node(Registry& registry);
void add_log_node(Registry& registry);
}  // namespace visatec
