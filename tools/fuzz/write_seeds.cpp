// Writes a fuzz target's seed corpus (seed_corpus.hpp) into a folder, for
// run-fuzzers.sh:  visatec-fuzz-seeds SEED_LIST SOURCE_DIR OUT_FOLDER
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <exception>

#include "seed_corpus.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SEED_LIST SOURCE_DIR OUT_FOLDER\n", argv[0]);
    return 2;
  }
  try {
    std::filesystem::create_directories(argv[3]);
    std::size_t count = 0;
    for (const auto& seed : visatec::fuzz::read_seed_list(argv[1], argv[2])) {
      std::ofstream out(std::filesystem::path(argv[3]) / seed.name, std::ios::binary);
      out.write(seed.bytes.data(), std::streamsize(seed.bytes.size()));
      if (!out) throw std::runtime_error("cannot write " + seed.name);
      ++count;
    }
    std::printf("%zu seeds in %s\n", count, argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "visatec-fuzz-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
