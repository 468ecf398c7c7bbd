#pragma once
// Reading the `nodes:` section of a graph file: each node's type, parameters
// and inputs, with where they were written, handed to the GraphBuilder. YAML
// structure problems (unknown keys, a map where a name belongs) are reported
// here; everything about types, parameters and ports is the builder's.
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "graph_substitution.hpp"
#include "visatec/engine/graph_builder.hpp"
#include "visatec/engine/registry.hpp"
#include "yaml_reading.hpp"

namespace visatec::detail {

class NodeReader {
 public:
  NodeReader(const YamlDocument& doc, const GraphParameters& params, const Registry& registry, GraphBuilder& builder)
      : doc_(doc), params_(params), registry_(registry), builder_(builder) {}

  // The `nodes:` section of `root`.
  void read(const YAML::Node& root);
  // The registered type of a node read, for reading --set values; null when
  // there is no such node or its type is unknown.
  const NodeSpec* spec_of(const std::string& id) const;

 private:
  void read_nodes(const YAML::Node& nodes);
  void read_node(const std::string& id, const YAML::Node& key, const YAML::Node& body);
  void read_node_params(GraphBuilder::NodeBuilder& node, const NodeSpec& spec, const YAML::Node& params,
                        const YAML::Node& params_key);
  void read_node_inputs(const std::string& id, const YAML::Node& inputs, const YAML::Node& inputs_key);
  void read_reference(Connection& c, const YAML::Node& key, const YAML::Node& entry, const std::string& input);
  void error(SourceLocation at, std::string message) { builder_.report(Diagnostic{std::move(at), std::move(message), {}}); }
  void error(const YAML::Node& n, std::string message) { error(doc_.where(n), std::move(message)); }
  void report_duplicates(const YAML::Node& map, const std::string& what) {
    for (auto& d : doc_.duplicate_keys(map, what)) builder_.report(std::move(d));
  }

  const YamlDocument& doc_;
  const GraphParameters& params_;
  const Registry& registry_;
  GraphBuilder& builder_;
  YAML::Node root_;
  std::map<std::string, const NodeSpec*> specs_;  // node id -> its registered type
};

}  // namespace visatec::detail
