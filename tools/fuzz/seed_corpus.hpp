#pragma once
// The fuzz targets' seed corpora, listed in tools/fuzz/seeds/<target>.txt, one
// seed a line, paths relative to the source tree:
//   PATH          the file, or every regular file directly in the folder PATH
//   N@PATH        the same with the byte N (0..255) put first: the targets
//                 that serve several readers pick the reader by the first byte
//   N@PATH!payload  an estimator database's payload alone (container header
//                 and checksum cut off, database_file.hpp)
// Empty lines and lines starting with '#' are skipped.
#include <filesystem>
#include <string>
#include <vector>

namespace visatec::fuzz {

struct Seed {
  std::string name;   // a file name for the corpus folder
  std::string bytes;
};

// Throws std::runtime_error naming the list and line of a seed that is missing.
std::vector<Seed> read_seed_list(const std::filesystem::path& list, const std::filesystem::path& source_dir);

}  // namespace visatec::fuzz
