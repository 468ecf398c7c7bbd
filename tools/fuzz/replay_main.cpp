// An ordinary program around a fuzz target, for ctest: feeds every input kept in
// the target's regression folder (tests/fuzz/regressions/<target>/) to
// LLVMFuzzerTestOneInput; while that folder is empty, the seed corpus's small
// files instead, so that the test always runs the target. A finding aborts.
//   replay REGRESSION_FOLDER SEED_LIST SOURCE_DIR
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "seed_corpus.hpp"
#include "visatec/engine/parallel_for.hpp"
#include "visatec/engine/sanitizers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

#if defined(VISATEC_ADDRESS_SANITIZER) || defined(VISATEC_THREAD_SANITIZER)
#define VISATEC_REPLAY_SANITIZED 1
#endif

#ifdef VISATEC_REPLAY_SANITIZED
// ASan and TSan reserve terabytes of address space for their shadow memory, so
// an RLIMIT_AS fails their every later mapping (the asan and tsan presets'
// replays could not allocate 200 MB): their allocators take the limit instead,
// and one allocation over it is a report that aborts.
extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=32768"; }
extern "C" const char* __tsan_default_options() { return "max_allocation_size_mb=32768"; }
#endif

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s REGRESSION_FOLDER SEED_LIST SOURCE_DIR\n", argv[0]);
    return 2;
  }
  visatec::configure_threads_for_sanitizer();
  // As libFuzzer's memory limit does: an input that makes a reader allocate
  // what a corrupt header claims fails here too, overcommitting or not.
#ifndef VISATEC_REPLAY_SANITIZED
  rlimit memory{};
  ::getrlimit(RLIMIT_AS, &memory);
  memory.rlim_cur = std::min<rlim_t>(memory.rlim_max, rlim_t(32) << 30);
  ::setrlimit(RLIMIT_AS, &memory);
#endif
  namespace fs = std::filesystem;
  std::vector<fs::path> regressions;
  std::error_code ec;
  if (fs::is_directory(argv[1], ec))
    for (const auto& entry : fs::directory_iterator(argv[1]))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') regressions.push_back(entry.path());
  std::sort(regressions.begin(), regressions.end());
  auto run = [](const std::string& name, const std::string& bytes) {
    std::printf("replaying %s (%zu bytes)\n", name.c_str(), bytes.size());
    std::fflush(stdout);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  };
  for (const auto& file : regressions) {
    std::ifstream in(file, std::ios::binary);
    run(file.string(), std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
  }
  if (!regressions.empty()) {
    std::printf("%zu regression inputs replayed\n", regressions.size());
    return 0;
  }
  constexpr std::size_t kSmall = 64 * 1024;
  std::size_t replayed = 0;
  for (const auto& seed : visatec::fuzz::read_seed_list(argv[2], argv[3]))
    if (seed.bytes.size() <= kSmall) {
      run(seed.name, seed.bytes);
      ++replayed;
    }
  std::printf("no regression inputs; %zu seed inputs replayed\n", replayed);
  return replayed > 0 ? 0 : 1;
}
