#pragma once
// The plugins a graph names (`plugins:`, relative to the graph file) and those
// given on the command line (--plugin), and its Python node files (`python:`),
// loaded into the registry before the nodes are read.
#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "graph_substitution.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec::detail {

// Loads `extra` (reported at the top of the file) and then the `plugins:`
// list; returns the libraries loaded.
std::vector<std::filesystem::path> load_plugins(const YamlDocument& doc, const YAML::Node& root,
                                                const std::vector<std::filesystem::path>& extra,
                                                const GraphParameters& params, const std::filesystem::path& base,
                                                Registry& registry, const Report& report);

// Loads the node types of the `python:` list (python_nodes.hpp); a file that
// fails to load is reported at its entry.
void load_python_files(const YamlDocument& doc, const YAML::Node& root, const GraphParameters& params,
                       const std::filesystem::path& base, Registry& registry, const Report& report);

}  // namespace visatec::detail
