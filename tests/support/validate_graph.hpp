#pragma once
// What `visatec validate` reports for a graph text: every problem as
// `graph.yaml:LINE:COL: error: ...`, so tests can assert where it points.
#include <filesystem>
#include <string>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec::test {

// The formatted diagnostics of `yaml` loaded as graph.yaml from `folder`
// (relative paths are resolved there); empty when the graph is valid.
inline std::string validate_graph(Registry& registry, const std::string& yaml,
                                  const std::filesystem::path& folder = std::filesystem::current_path()) {
  const LoadResult loaded = load_graph_text(yaml, "graph.yaml", registry, {}, folder);
  return format_diagnostics(loaded.diagnostics);
}

}  // namespace visatec::test
