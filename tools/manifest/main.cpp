// visatec-manifest MODULE [-o FILE]: loads MODULE into an empty registry and
// writes the node types and value types it registered, with their contracts,
// to FILE (default: MODULE with the extension .json, where the registry looks).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/registry.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::filesystem::path module, output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if ((args[i] == "-o" || args[i] == "--output") && i + 1 < args.size()) {
      output = args[++i];
    } else if (module.empty() && !args[i].empty() && args[i][0] != '-') {
      module = args[i];
    } else {
      module.clear();
      break;
    }
  }
  if (module.empty()) {
    std::cerr << "usage: visatec-manifest MODULE [-o FILE]\n";
    return 2;
  }
  if (output.empty()) output = visatec::manifest_path_for(module);
  try {
    visatec::Registry registry;
    // The module's value types: those it registers, and those registered
    // before it to which it adds a literal form (a seed parser).
    std::set<std::string> types_before, parsed_before;
    for (const auto* t : registry.types()) {
      types_before.insert(t->name);
      if (t->from_literal) parsed_before.insert(t->name);
    }
    registry.load_library(module);
    std::vector<std::string> node_types, value_types;
    for (const auto* spec : registry.nodes()) node_types.push_back(spec->type());
    for (const auto* t : registry.types())
      if (!types_before.count(t->name) || (t->from_literal && !parsed_before.count(t->name)))
        value_types.push_back(t->name);
    const std::string text = visatec::manifest_json(registry, module, node_types, value_types);
    // Written whole, then renamed: a reader never sees half a manifest.
    const std::filesystem::path partial = output.string() + ".partial";
    {
      std::ofstream out(partial, std::ios::binary | std::ios::trunc);
      out << text;
      if (!out) throw std::runtime_error("cannot write " + partial.string());
    }
    std::filesystem::rename(partial, output);
  } catch (const std::exception& e) {
    std::cerr << "visatec-manifest: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
