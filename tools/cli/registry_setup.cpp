#include "registry_setup.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "visatec/engine/module_directories.hpp"

namespace visatec::cli {

namespace {

std::filesystem::path program_prefix() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : self.parent_path().parent_path();
}

// lib/visatec in the build tree, LIBDIR/visatec when installed.
std::vector<std::filesystem::path> library_folders() {
  const auto prefix = program_prefix();
  std::vector<std::filesystem::path> out;
  for (const char* lib : {"lib", VISATEC_INSTALL_LIBDIR}) {
    auto folder = prefix / lib / "visatec";
    if (std::find(out.begin(), out.end(), folder) == out.end()) out.push_back(folder);
  }
  return out;
}

}  // namespace

std::vector<std::filesystem::path> module_directories() {
  std::vector<std::filesystem::path> installed;
  for (const auto& folder : library_folders()) installed.push_back(folder / "modules");
  return visatec::module_directories(installed);
}

std::filesystem::path helper_library(const std::string& name) {
  std::error_code ec;
  for (const auto& folder : library_folders())
    if (std::filesystem::is_regular_file(folder / name, ec)) return folder / name;
  return {};
}

bool setup_registry(Registry& registry, const std::vector<std::string>& plugins) {
  try {
    for (const auto& folder : module_directories()) registry.add_module_directory(folder);
  } catch (const RegistryError& e) {
    std::cerr << "visatec: error: " << e.what() << "\n";
    return false;
  }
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
