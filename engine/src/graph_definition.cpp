#include "visatec/engine/graph_definition.hpp"

namespace visatec {

bool PrepareStep::pending() const {
  std::error_code error;
  return unless_exists.empty() || !std::filesystem::exists(unless_exists, error);
}

const NodeDefinition* GraphDefinition::find_node(std::string_view id) const {
  const int i = node_index(id);
  return i < 0 ? nullptr : &nodes_[std::size_t(i)];
}

int GraphDefinition::node_index(std::string_view id) const {
  auto it = index_.find(std::string(id));
  return it == index_.end() ? -1 : it->second;
}

std::string GraphDefinition::output_name(PortRef port) const { return node(port.node).id + "." + output(port).name; }

std::string GraphDefinition::input_name(PortRef port) const { return node(port.node).id + "." + input(port).name; }

}  // namespace visatec
