#pragma once
// The registry every command starts from: built-in nodes plus --plugin libraries.
#include <string>
#include <vector>

#include "visatec/engine/registry.hpp"

namespace visatec::cli {

// Registers the built-in nodes and loads `plugins`; on a plugin error prints
// it and returns false.
bool setup_registry(Registry& registry, const std::vector<std::string>& plugins);

}  // namespace visatec::cli
