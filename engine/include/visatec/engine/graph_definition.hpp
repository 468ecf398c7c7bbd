#pragma once
// GraphDefinition: a graph file after loading and checking. Every node has a
// registered spec and fully resolved, checked parameters; every edge joins an
// existing output to an existing input of a matching type. The executor runs it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

struct EdgeDefinition {
  std::string from_node;
  std::string from_port;
  std::string to_node;
  std::string to_port;
  // A feedback edge carries the value of tick t to tick t + 1; `seed` is what
  // the consumer sees at tick 0.
  bool feedback = false;
  Value seed;
  SourceLocation where;
};

struct NodeDefinition {
  std::string id;
  const NodeSpec* spec = nullptr;
  Params params;
  SourceLocation where;
  // Where each parameter was written (its value, or the --set on the command
  // line); parameters left at their defaults are absent.
  std::map<std::string, SourceLocation, std::less<>> param_where;
};

// Run settings a graph may carry in its `run:` section; the command line wins.
struct GraphRunSettings {
  std::optional<std::int64_t> max_ticks;
  std::optional<int> threads;
  std::optional<int> max_in_flight;
};

struct GraphDefinition {
  std::string name;
  std::string description;
  std::filesystem::path file;  // the YAML file (empty when built in code)
  std::map<std::string, ParamValue> params;  // graph parameters after --set
  std::vector<std::filesystem::path> plugins;
  std::vector<NodeDefinition> nodes;  // in file order
  std::vector<EdgeDefinition> edges;
  GraphRunSettings run;

  const NodeDefinition* find_node(const std::string& id) const;
  std::filesystem::path directory() const { return file.empty() ? std::filesystem::path() : file.parent_path(); }
};

}  // namespace visatec
