#include "visatec/engine/graph_definition.hpp"

namespace visatec {

const NodeDefinition* GraphDefinition::find_node(const std::string& id) const {
  for (const auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

}  // namespace visatec
