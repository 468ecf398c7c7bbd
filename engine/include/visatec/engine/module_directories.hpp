#pragma once
// Where a program finds the node modules' manifests (module_manifest.hpp).
#include <filesystem>
#include <vector>

namespace visatec {

// The folders of $VISATEC_MODULE_PATH (colon-separated) when it is set, else
// those of `installed` that exist (lib/visatec/modules beside the program or
// the engine's library).
std::vector<std::filesystem::path> module_directories(const std::vector<std::filesystem::path>& installed);

}  // namespace visatec
