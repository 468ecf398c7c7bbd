#pragma once
// The registry every command starts from: the node areas' manifests plus
// --plugin libraries. No module is loaded here; a module loads when a graph
// first needs one of its node types (registry.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/engine/registry.hpp"

namespace visatec::cli {

// Where the modules and their manifests lie: the folders in $VISATEC_MODULE_PATH
// (colon-separated) when it is set, else lib/visatec/modules beside the
// program's bin/ folder (the build tree and an installed prefix alike).
std::vector<std::filesystem::path> module_directories();

// A helper library of the program (lib/visatec/NAME beside bin/); empty when missing.
std::filesystem::path helper_library(const std::string& name);

// Reads the manifests and loads `plugins`; on an error prints it and returns false.
bool setup_registry(Registry& registry, const std::vector<std::string>& plugins);

}  // namespace visatec::cli
