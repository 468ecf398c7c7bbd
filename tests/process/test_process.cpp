// visatec::run_process: argv only, working directory, environment, a timeout
// that kills, captured stdout/stderr, and errors that name the program and why.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/scratch_files.hpp"
#include "visatec/engine/process.hpp"

namespace fs = std::filesystem;
using namespace visatec;
using namespace std::chrono_literals;

namespace {

using Clock = std::chrono::steady_clock;

ProcessResult shell(const std::string& script, ProcessOptions options = {}) {
  options.argv = {"/bin/sh", "-c", script};
  return run_process(options);
}

fs::path scratch(const std::string& name) { return visatec::test::scratch_folder("process/" + name); }

}  // namespace

TEST_CASE("a program that exits 0 gives its stdout and stderr apart", "[process]") {
  const auto r = shell("echo out; echo err >&2; echo more");
  CHECK(r.exit_code == 0);
  CHECK(r.output == "out\nmore\n");
  CHECK(r.error_output == "err\n");
  CHECK(r.wall_seconds >= 0.0);
}

TEST_CASE("merge_stderr interleaves stderr with stdout as written", "[process]") {
  const auto r = shell("echo a; echo b >&2; echo c", {.merge_stderr = true});
  CHECK(r.output == "a\nb\nc\n");
  CHECK(r.error_output.empty());
}

TEST_CASE("argv reaches the program as it is, never through a shell", "[process]") {
  const auto dir = scratch("argv");
  const auto marker = dir / "ran";
  const auto r = run_process({.argv = {"printf", "%s|", "a b", "$(touch " + marker.string() + ")", "'q'", ""}});
  CHECK(r.output == "a b|$(touch " + marker.string() + ")|'q'||");
  CHECK_FALSE(fs::exists(marker));
  fs::remove_all(dir);
}

TEST_CASE("a non-zero exit throws with the program, its status and its stderr", "[process]") {
  CHECK_THROWS_AS(shell("exit 3"), ProcessError);
  CHECK_THROWS_WITH(shell("echo noise; echo the reason >&2; exit 3"),
                    Catch::Contains("'/bin/sh' exited with status 3") && Catch::Contains("the reason") &&
                        !Catch::Contains("noise"));
  // No stderr: the end of stdout says why.
  CHECK_THROWS_WITH(shell("echo only stdout; exit 4"), Catch::Contains("status 4") && Catch::Contains("only stdout"));
  const auto r = shell("echo why >&2; exit 3", {.check_exit_status = false});
  CHECK(r.exit_code == 3);
  CHECK(r.error_output == "why\n");
}

TEST_CASE("death by a signal is reported with the signal", "[process]") {
  CHECK_THROWS_WITH(shell("kill -9 $$"), Catch::Contains("'/bin/sh' was killed by signal 9"));
  CHECK(shell("kill -9 $$", {.check_exit_status = false}).exit_code == 128 + 9);
}

TEST_CASE("a program that runs past the timeout is killed within the timeout + 1 s", "[process]") {
  auto start = Clock::now();
  CHECK_THROWS_WITH(run_process({.argv = {"sleep", "30"}, .timeout = 300ms}),
                    Catch::Contains("'sleep' did not finish within 0.3 s and was killed"));
  CHECK(Clock::now() - start < 1300ms);
  // A shell waiting for a child of its own, which holds the output pipes too:
  // both go, and what it wrote so far is in the message.
  start = Clock::now();
  CHECK_THROWS_WITH(shell("echo started; sleep 30; echo never", {.timeout = 300ms}),
                    Catch::Contains("did not finish") && Catch::Contains("started"));
  CHECK(Clock::now() - start < 1300ms);
  // Even when the failure is not checked, a timeout is an error.
  CHECK_THROWS_AS(shell("sleep 30", {.timeout = 200ms, .check_exit_status = false}), ProcessError);
  // One that finishes in time is not disturbed.
  CHECK(shell("sleep 0.1; echo done", {.timeout = 5s}).output == "done\n");
}

TEST_CASE("a cancelled program is killed with what it started, within 0.5 s", "[process]") {
  std::atomic<bool> cancel{false};
  std::thread canceller([&] {
    std::this_thread::sleep_for(200ms);
    cancel = true;
  });
  const auto start = Clock::now();
  CHECK_THROWS_WITH(shell("sleep 30; echo never", {.cancel = &cancel}), Catch::Contains("'/bin/sh' was cancelled"));
  CHECK(Clock::now() - start < 700ms);
  canceller.join();
  // Already cancelled: killed at once, even with no timeout and quiet output.
  CHECK_THROWS_WITH(run_process({.argv = {"sleep", "30"}, .cancel = &cancel}), Catch::Contains("cancelled"));
  // A flag that stays false changes nothing.
  std::atomic<bool> never{false};
  CHECK(shell("echo done", {.cancel = &never}).output == "done\n");
}

TEST_CASE("a program that cannot start is an error naming it and the cause", "[process]") {
  CHECK_THROWS_WITH(run_process({.argv = {"no-such-visatec-program"}}),
                    Catch::Contains("cannot start 'no-such-visatec-program': not found in PATH"));
  CHECK_THROWS_WITH(run_process({.argv = {"/nonexistent/bin/tool"}}),
                    Catch::Contains("cannot start '/nonexistent/bin/tool': No such file or directory"));
  const auto dir = scratch("cannot_start");
  const auto not_executable = dir / "script.sh";
  std::ofstream(not_executable) << "#!/bin/sh\necho hi\n";
  fs::permissions(not_executable, fs::perms::owner_read | fs::perms::owner_write);
  CHECK_THROWS_WITH(run_process({.argv = {not_executable.string()}}),
                    Catch::Contains("cannot start '" + not_executable.string() + "': Permission denied"));
  CHECK_THROWS_WITH(run_process({.argv = {"true"}, .working_directory = dir / "absent"}),
                    Catch::Contains("cannot start 'true': its working directory") && Catch::Contains("absent") &&
                        Catch::Contains("does not exist"));
  CHECK_THROWS_AS(run_process({}), ProcessError);
  fs::remove_all(dir);
}

TEST_CASE("the working directory and environment additions reach the program", "[process]") {
  const auto dir = scratch("cwd_env");
  ::setenv("VISATEC_PROCESS_KEPT", "kept", 1);
  ::setenv("VISATEC_PROCESS_REPLACED", "old", 1);
  const auto r = shell("pwd; echo $VISATEC_PROCESS_ADDED $VISATEC_PROCESS_REPLACED $VISATEC_PROCESS_KEPT",
                       {.working_directory = dir,
                        .environment = {{"VISATEC_PROCESS_ADDED", "added"}, {"VISATEC_PROCESS_REPLACED", "new"}}});
  CHECK(r.output == fs::canonical(dir).string() + "\nadded new kept\n");
  ::unsetenv("VISATEC_PROCESS_KEPT");
  ::unsetenv("VISATEC_PROCESS_REPLACED");
  fs::remove_all(dir);
}

TEST_CASE("large outputs on both streams at once do not block", "[process]") {
  const auto r = shell("head -c 1000000 /dev/zero; head -c 700000 /dev/zero >&2; head -c 300000 /dev/zero",
                       {.timeout = 30s});
  CHECK(r.output.size() == 1300000);
  CHECK(r.error_output.size() == 700000);
}

TEST_CASE("a program that exits while its own child still holds the pipes returns", "[process]") {
  const auto start = Clock::now();
  const auto r = shell("sleep 5 & echo done");
  CHECK(r.output == "done\n");
  CHECK(Clock::now() - start < 3s);
}

TEST_CASE("output_tail keeps the end of long output, from a line start", "[process]") {
  CHECK(output_tail("short\n\n") == "short");
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "line " + std::to_string(i) + "\n";
  const auto tail = output_tail(text, 100);
  CHECK(tail.rfind("...line ", 0) == 0);
  CHECK(tail.size() <= 103);
  CHECK(tail.substr(tail.size() - 8) == "line 999");
}
