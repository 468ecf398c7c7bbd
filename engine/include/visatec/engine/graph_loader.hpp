#pragma once
// Loading a graph file: parse the YAML, load its plugins, resolve ${params}
// and --set overrides, check every node, parameter and edge against the
// registered contracts, and report all problems at once.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/graph_definition.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

struct LoadOptions {
  // "NAME=VALUE" sets a graph parameter; "NODE.PARAM=VALUE" a node parameter.
  // VALUE is read as a YAML scalar or list (2, 2.5, true, text, [1, 2]).
  std::vector<std::string> overrides;
  // Extra plugin libraries (--plugin), loaded before the graph's own.
  std::vector<std::filesystem::path> plugins;
};

struct LoadResult {
  std::optional<GraphDefinition> graph;  // set when there are no diagnostics
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return graph.has_value(); }
};

// Loads plugins into `registry` (the graph's `plugins:` and options.plugins).
LoadResult load_graph_file(const std::filesystem::path& file, Registry& registry, const LoadOptions& options = {});
// The same for YAML text; `file_name` is what diagnostics name.
LoadResult load_graph_text(const std::string& yaml, const std::string& file_name, Registry& registry,
                           const LoadOptions& options = {},
                           const std::filesystem::path& base_directory = std::filesystem::current_path());

// Throws ConfigError instead of returning diagnostics.
GraphDefinition load_graph_or_throw(const std::filesystem::path& file, Registry& registry,
                                    const LoadOptions& options = {});

}  // namespace visatec
