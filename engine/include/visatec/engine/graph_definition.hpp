#pragma once
// GraphDefinition: a checked graph, as GraphBuilder::build() (and the YAML
// loader through it) returns it, immutable. Nodes are held by index, in the
// order they were added; every edge joins an output port to an input port by
// node and port index, resolved once, so that the executor never looks a name
// up. Ids, types, parameters and source locations stay for tools and messages.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

namespace detail {
class BuildRun;
}

// A port of a node in a graph: node index, and the port's index among the
// node's inputs or outputs (NodeSpec::inputs() / outputs()).
struct PortRef {
  int node = -1;
  int port = -1;
  friend bool operator==(const PortRef&, const PortRef&) = default;
};

struct EdgeDefinition {
  PortRef from;  // an output
  PortRef to;    // an input
  // A feedback edge carries the value of tick t to tick t + 1; `seed` is what
  // the consumer sees at tick 0.
  bool feedback = false;
  Value seed;
  SourceLocation where;
};

struct NodeDefinition {
  std::string id;
  const NodeSpec* spec = nullptr;  // never null in a built graph
  Params params;                   // every declared parameter, defaults filled in
  SourceLocation where;
  // Where each parameter was written (its value, or the --set on the command
  // line); parameters left at their defaults are absent.
  std::map<std::string, SourceLocation, std::less<>> param_where;
  // Per input port: the index of the edge into it, or -1 when unconnected.
  std::vector<int> input_edges;
  // Per output port: the indices of the edges out of it.
  std::vector<std::vector<int>> output_edges;

  const std::string& type() const { return spec->type(); }
};

// Run settings a graph may carry in its `run:` section; the command line wins.
struct GraphRunSettings {
  std::optional<std::int64_t> max_ticks;
  std::optional<int> threads;
  std::optional<int> max_in_flight;
};

// A graph to run before this one (`prepare:`), unless a file it makes is there
// already: the demonstrator trains its object's knowledge base once, then
// reuses it. Paths are resolved against the graph file's folder.
struct PrepareStep {
  std::filesystem::path graph;
  std::filesystem::path unless_exists;  // empty: always run
  std::vector<std::string> overrides;   // "NAME=VALUE", as --set
  SourceLocation where;                 // the step in the graph file

  // The step has to run: no `unless_exists`, or that file is missing.
  bool pending() const;
};

class GraphDefinition {
 public:
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  const std::filesystem::path& file() const { return file_; }  // empty when built in code
  // The folder relative parameter paths were resolved against.
  const std::filesystem::path& directory() const { return directory_; }
  const std::map<std::string, ParamValue>& params() const { return params_; }  // graph parameters after --set
  const std::vector<std::filesystem::path>& plugins() const { return plugins_; }
  const GraphRunSettings& run() const { return run_; }
  const std::vector<PrepareStep>& prepare() const { return prepare_; }
  // Built with GraphBuilder::structure_only: fit to show, not to run.
  bool structure_only() const { return structure_only_; }

  const std::vector<NodeDefinition>& nodes() const { return nodes_; }  // in the order they were added
  const std::vector<EdgeDefinition>& edges() const { return edges_; }
  const NodeDefinition& node(int index) const { return nodes_[std::size_t(index)]; }
  const NodeDefinition* find_node(std::string_view id) const;
  int node_index(std::string_view id) const;  // -1 when absent

  const PortSpec& output(PortRef port) const { return node(port.node).spec->outputs()[std::size_t(port.port)]; }
  const PortSpec& input(PortRef port) const { return node(port.node).spec->inputs()[std::size_t(port.port)]; }
  // "node.port", for messages and tools.
  std::string output_name(PortRef port) const;
  std::string input_name(PortRef port) const;

 private:
  friend class GraphBuilder;
  friend class detail::BuildRun;
  std::string name_;
  std::string description_;
  std::filesystem::path file_;
  std::filesystem::path directory_;
  std::map<std::string, ParamValue> params_;
  std::vector<std::filesystem::path> plugins_;
  GraphRunSettings run_;
  std::vector<PrepareStep> prepare_;
  bool structure_only_ = false;
  std::vector<NodeDefinition> nodes_;
  std::vector<EdgeDefinition> edges_;
  std::unordered_map<std::string, int> index_;  // node id -> index
  // Contracts given to the builder directly rather than through the registry.
  std::vector<std::shared_ptr<const NodeSpec>> own_specs_;
};

}  // namespace visatec
