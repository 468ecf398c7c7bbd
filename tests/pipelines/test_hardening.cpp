// Hardening end to end: a servo run stopped by SIGINT or SIGTERM keeps its CSV
// and writes its trace, and a short closed-loop soak (visatec-robot-soak)
// against `visatec robotd` with random link faults over TCP and a pty passes
// every check (README "Hardening").
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support/process_helpers.hpp"
#include "support/scratch_files.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kPipeline = std::string(VISATEC_SOURCE_DIR) + "/pipelines/servo_center.yaml";

int csv_rows(const fs::path& csv) {
  std::ifstream in(csv);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines - 1;
}

}  // namespace

TEST_CASE("a servo run stopped by a signal keeps its CSV rows, closes its nodes and writes its trace",
          "[hardening][signals]") {
  const int signal_number = GENERATE(SIGINT, SIGTERM);
  INFO("signal " << signal_number);
  const fs::path dir = visatec::test::scratch_folder("hardening_signal_" + std::to_string(signal_number));
  const fs::path trace = dir / "trace.json";
  // An endless loop (no iteration limit, never centred) on small renders.
  const std::vector<std::string> argv{VISATEC_CLI, "run", kPipeline, "--set", "output=" + dir.string(), "--set",
                                      "tolerance=0", "--set", "supervisor.stop_when_centered=false", "--set",
                                      "supervisor.max_iterations=0", "--set", "camera.width=80", "--set",
                                      "camera.height=60", "--set", "camera.antialias=0", "--trace", trace.string()};
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(VISATEC_CLI, args.data());
    ::_exit(127);
  }
  // Until a few iterations are in the CSV (a loaded machine may take long to start).
  const auto begin = std::chrono::steady_clock::now();
  while (csv_rows(dir / "servo.csv") < 3 && std::chrono::steady_clock::now() - begin < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int rows_before = csv_rows(dir / "servo.csv");
  ::kill(pid, signal_number);
  int status = 0;
  const auto stopped = std::chrono::steady_clock::now();
  ::waitpid(pid, &status, 0);
  CHECK(std::chrono::steady_clock::now() - stopped < std::chrono::seconds(10));
  REQUIRE(rows_before >= 3);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + signal_number);
  // Nothing written is lost, and every row is whole.
  CHECK(csv_rows(dir / "servo.csv") >= rows_before);
  std::ifstream csv(dir / "servo.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line.rfind("iteration,state,", 0) == 0);
  while (std::getline(csv, line)) CHECK(std::count(line.begin(), line.end(), ',') == 13);
  CHECK(fs::exists(dir / "servo_error.png"));  // servo.Log's close() ran
  REQUIRE(fs::exists(trace));
  std::ifstream in(trace);
  const auto doc = nlohmann::json::parse(in);
  CHECK(doc["traceEvents"].size() > 3);
}

TEST_CASE("a short closed-loop soak with random link faults over TCP and a pty passes every check",
          "[hardening][soak]") {
  const fs::path dir = visatec::test::scratch_folder("hardening_soak");
  auto r = visatec::test::run_process({VISATEC_ROBOT_SOAK, "-o", dir.string(), "--iterations", "20",
                                       "--run-iterations", "10", "--seed", "3", "--fault-probability", "0.1",
                                       "--motion-time", "0.05", "--heartbeat-timeout", "0.5", "--slow-reply", "0.2",
                                       "--width", "80", "--height", "60"});
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string table = visatec::test::read_file(dir / "soak.md");
  CHECK_THAT(table, Catch::Contains("| servo iterations (CSV rows) | 20 | 20 |"));
  CHECK_THAT(table, Catch::Contains("| failed checks | 0 | 0 |"));
}

TEST_CASE("an image file that is not an image is refused before the run, at the parameter, naming the file",
          "[hardening][images]") {
  const fs::path dir = visatec::test::scratch_folder("hardening_image");
  fs::create_directories(dir / "in");
  fs::copy_file(std::string(VISATEC_SOURCE_DIR) + "/pipelines/images/pic5.png", dir / "in/a.png");
  visatec::test::write_file(dir / "in/b.png", "not a PNG, text\n");
  auto r = visatec::test::run_process({VISATEC_CLI, "run", std::string(VISATEC_SOURCE_DIR) +
                                       "/pipelines/example_edges.yaml", "--set", "input=" + (dir / "in/*.png").string(),
                                       "--set", "output=" + (dir / "out").string()});
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("example_edges.yaml:14:20: error: node 'read' (image.Read): parameter 'path': '" +
                                       (dir / "in/b.png").string() + "' is not an image OpenCV can read"));
  CHECK_FALSE(fs::exists(dir / "out"));  // nothing ran
}
