#pragma once
// The file names image.Read and image.Write work with.
#include <filesystem>
#include <string>
#include <vector>

namespace visatec {

// The files `pattern` names: a file, every image in a directory, or a glob
// (*, ?, [...]); sorted by name. Empty when nothing matches.
std::vector<std::filesystem::path> expand_image_paths(const std::string& pattern);
// "{tick}" -> 17, "{tick:04}" -> 0017.
std::string format_tick_path(const std::string& pattern, long long tick);

}  // namespace visatec
