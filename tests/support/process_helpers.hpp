#pragma once
// Running the visatec CLI from tests: exit code and stdout + stderr together,
// as a terminal shows them; a non-zero exit is a result, not an error.
#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "visatec/engine/process.hpp"

namespace visatec::test {

// A guard against a hung program, below ctest's 300 s per test.
inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(240)) {
  return visatec::run_process({.argv = argv, .timeout = timeout, .merge_stderr = true, .check_exit_status = false});
}

// Waits until process `pid` runs `program` and catches `signal_number` (the bit in
// the SigCgt mask of /proc/PID/status), so that a test signals a program only once
// its handler is in place, however long a loaded machine or a sanitizer build takes
// to start it. Until its exec the forked child is still the test program, whose
// own handlers (Catch2 catches SIGINT and SIGTERM) must not count. False if it did
// not within `timeout` (or the process is gone).
inline bool wait_for_signal_handler(pid_t pid, const std::string& program, int signal_number,
                                    std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  const std::string proc = "/proc/" + std::to_string(pid);
  do {
    std::error_code error;
    const std::filesystem::path running = std::filesystem::read_symlink(proc + "/exe", error);
    if (!error && std::filesystem::equivalent(running, program, error)) {
      std::ifstream status(proc + "/status");
      if (!status) return false;
      for (std::string line; std::getline(status, line);)
        if (line.rfind("SigCgt:", 0) == 0 &&
            (std::stoull(line.substr(7), nullptr, 16) >> (signal_number - 1) & 1u) != 0)
          return true;
    } else {
      std::ifstream status(proc + "/status");  // gone, or a zombie: it exited before
      std::string line;
      while (std::getline(status, line) && line.rfind("State:", 0) != 0) {
      }
      if (!status || line.find('Z') != std::string::npos) return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < until);
  return false;
}

}  // namespace visatec::test
