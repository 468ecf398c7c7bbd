#pragma once
// The node types of the demonstrator area, one per file.
namespace visatec {
class Registry;
void add_demonstrator_supervisor_node(Registry& registry);
void add_demonstrator_log_node(Registry& registry);
}  // namespace visatec
