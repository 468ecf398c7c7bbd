#pragma once
// Runs a program to completion: by argv (posix_spawn, never a shell), in a
// chosen folder, with environment additions, a timeout that kills it, and its
// stdout and stderr captured. For POV-Ray, gnuplot and tests that run the CLI.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace visatec {

struct ProcessOptions {
  // argv[0] without a '/' is looked up in this process's PATH.
  std::vector<std::string> argv;
  // Empty: this process's working directory.
  std::filesystem::path working_directory;
  // NAME, value pairs added to this process's environment (replacing a NAME it has).
  std::vector<std::pair<std::string, std::string>> environment;
  // Zero: no limit. Otherwise the program and everything it started (its
  // process group) are killed when it runs longer.
  std::chrono::milliseconds timeout{0};
  // stderr into `output`, interleaved as written (what a terminal would show).
  bool merge_stderr = false;
  // A non-zero exit or death by a signal throws ProcessError; false returns it.
  bool check_exit_status = true;
  // Set by another thread to stop the program early (a render pool whose
  // other view failed): within about 0.1 s of it turning true the program and
  // its process group are killed and ProcessError says "cancelled". Null: never.
  const std::atomic<bool>* cancel = nullptr;
};

struct ProcessResult {
  int exit_code = -1;        // 128 + n when killed by signal n
  std::string output;        // stdout (and stderr with merge_stderr)
  std::string error_output;  // stderr
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // user + system time of the program and the children it waited for
};

class ProcessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ProcessError naming the program and the cause when it cannot start
// (not found, not executable, no such working directory), runs past the
// timeout, is cancelled, or (with check_exit_status) fails; the last lines it wrote follow.
// stdin is /dev/null.
ProcessResult run_process(const ProcessOptions& options);

// The last `max_bytes` of `text`, starting at a line when one starts near
// there, for error messages.
std::string output_tail(const std::string& text, std::size_t max_bytes = 1500);

}  // namespace visatec
