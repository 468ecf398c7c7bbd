#pragma once
// Files for tests: an empty folder of their own under the build tree (kept
// after the run, so what a failed test wrote can be read), and whole-file
// reads and writes.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace visatec::test {

// BUILD/test_scratch/NAME, emptied; NAME may hold folders ("modules/x").
inline std::filesystem::path scratch_folder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(VISATEC_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file;
}

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace visatec::test
