#include "visatec/engine/module_directories.hpp"

#include <cstdlib>
#include <sstream>
#include <string>

namespace visatec {

std::vector<std::filesystem::path> module_directories(const std::vector<std::filesystem::path>& installed) {
  std::vector<std::filesystem::path> out;
  if (const char* path = std::getenv("VISATEC_MODULE_PATH")) {
    std::stringstream in(path);
    std::string folder;
    while (std::getline(in, folder, ':'))
      if (!folder.empty()) out.emplace_back(folder);
    return out;
  }
  std::error_code ec;
  for (const auto& folder : installed)
    if (std::filesystem::is_directory(folder, ec)) out.push_back(folder);
  return out;
}

}  // namespace visatec
