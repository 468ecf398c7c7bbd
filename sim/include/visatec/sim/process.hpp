#pragma once
// Runs a program by argv (posix_spawn, never a shell) in a given folder with
// its stdout and stderr captured to a file.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace visatec::sim {

struct ProcessResult {
  int exit_status = -1;  // the program's exit code; 128 + n when killed by signal n
};

// argv[0] without a '/' is looked up in PATH. `environment_overrides` are
// "NAME=value" entries replacing or adding to this process's environment.
// Throws SimError when the program cannot be started or outlives `timeout`
// (it is then killed).
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& working_directory,
                          const std::vector<std::string>& environment_overrides,
                          const std::filesystem::path& output_file, std::chrono::milliseconds timeout);

// The last `max_bytes` of a text file, for error messages ("" when unreadable).
std::string file_tail(const std::filesystem::path& file, std::size_t max_bytes = 1500);

}  // namespace visatec::sim
