#include "registry_setup.hpp"

#include <iostream>

#include "visatec/nodes/builtin_nodes.hpp"

namespace visatec::cli {

bool setup_registry(Registry& registry, const std::vector<std::string>& plugins) {
  register_builtin_nodes(registry);
  for (const auto& p : plugins) {
    try {
      registry.load_plugin(p);
    } catch (const RegistryError& e) {
      std::cerr << p << ":1:1: error: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace visatec::cli
