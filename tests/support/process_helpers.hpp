#pragma once
// Running the visatec CLI from tests: exit code and stdout + stderr together,
// as a terminal shows them; a non-zero exit is a result, not an error.
#include <chrono>
#include <string>
#include <vector>

#include "visatec/engine/process.hpp"

namespace visatec::test {

// A guard against a hung program, below ctest's 300 s per test.
inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(240)) {
  return visatec::run_process({.argv = argv, .timeout = timeout, .merge_stderr = true, .check_exit_status = false});
}

}  // namespace visatec::test
