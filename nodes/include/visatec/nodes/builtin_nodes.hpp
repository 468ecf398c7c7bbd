#pragma once
// Every node type that ships with visatec, registered by explicit calls.
namespace visatec {
class Registry;
void register_builtin_nodes(Registry& registry);
}  // namespace visatec
