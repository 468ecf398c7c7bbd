#pragma once
// Demonstrator nodes: demonstrator.Supervisor, demonstrator.Log.
namespace visatec {
class Registry;
void register_demonstrator_nodes(Registry& registry);
}  // namespace visatec
