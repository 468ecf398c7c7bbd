#pragma once
// Loading a graph file: parse the YAML, load its plugins, resolve ${params}
// and --set overrides, and hand every node, parameter and edge with its
// FILE:LINE:COL to a GraphBuilder, which checks them against the registered
// contracts; all problems are reported at once.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/graph_builder.hpp"
#include "visatec/engine/graph_definition.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

struct LoadOptions {
  // "NAME=VALUE" sets a graph parameter; "NODE.PARAM=VALUE" a node parameter.
  // VALUE is read as a YAML scalar or list (2, 2.5, true, text, [1, 2]).
  std::vector<std::string> overrides;
  // Extra plugin libraries (--plugin), loaded before the graph's own.
  std::vector<std::filesystem::path> plugins;
  // GraphBuilder::structure_only: no option checks or seed parsing, so no
  // module loads (`visatec graph`); the graph cannot be run.
  bool structure_only = false;
};

// The graph when there are no diagnostics.
using LoadResult = BuildResult;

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
