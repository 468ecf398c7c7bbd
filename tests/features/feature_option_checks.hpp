#pragma once
// What `visatec validate` reports about one feature node's parameters: a graph
// holding that node alone is loaded, and the diagnostics that name a parameter
// are returned (the node's unconnected inputs are reported too, and left out).
#include <string>
#include <vector>

#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/features_nodes.hpp"

namespace visatec::features::test_checks {

// The graph file's line of params[0]; params[i] is on the line after params[i - 1].
constexpr int kFirstParamLine = 6;

// `params`: `name: value` lines of the node's params map.
inline std::vector<Diagnostic> parameter_problems(const std::string& type, const std::vector<std::string>& params) {
  Registry registry;
  register_features_nodes(registry);
  std::string yaml = "graph: check\nnodes:\n  node:\n    type: " + type + "\n    params:\n";
  for (const auto& p : params) yaml += "      " + p + "\n";
  const LoadResult result = load_graph_text(yaml, "check.yaml", registry);
  std::vector<Diagnostic> problems;
  for (const auto& d : result.diagnostics)
    if (d.message.find("parameter '") != std::string::npos) problems.push_back(d);
  return problems;
}

}  // namespace visatec::features::test_checks
