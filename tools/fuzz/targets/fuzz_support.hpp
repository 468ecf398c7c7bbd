#pragma once
// What the fuzz targets share: a scratch folder for the readers that take a
// path, and the check that an error names the place it is about.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace visatec::fuzz {

// One folder per process, in memory where /dev/shm exists (a file is written
// for every input), removed at exit.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    std::error_code ec;
    const std::filesystem::path root =
        std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    auto path = root / ("visatec-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_folder(), ignored);
    });
    return path;
  }();
  return folder;
}

inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
}

// An error that does not say which file or input it is about is a finding:
// the project promises one clear error naming the place.
inline void require_names(const std::exception& error, const std::string& place) {
  if (std::string_view(error.what()).find(place) == std::string_view::npos) {
    std::fprintf(stderr, "fuzz: the error does not name '%s': %s\n", place.c_str(), error.what());
    std::abort();
  }
}

}  // namespace visatec::fuzz
