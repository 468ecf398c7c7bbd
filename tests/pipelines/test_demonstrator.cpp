// pipelines/demonstrator.yaml end to end at a small size: it trains a small
// knowledge base (prepare), finds the power socket, goes through states 1-4 to
// the optimal view, and repeats itself bit for bit; a robot link that drops
// mid-run is one clear error and leaves the CSV written so far.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/process_helpers.hpp"
#include "support/robotd_process.hpp"
#include "support/scratch_files.hpp"

namespace fs = std::filesystem;
using visatec::test::Robotd;
using visatec::test::run_process;

namespace {

const std::string kPipeline = std::string(VISATEC_SOURCE_DIR) + "/pipelines/demonstrator.yaml";

std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// A small training grid around the optimal views the full grid finds (theta
// 20, phi 90-160), so that CI trains 12 views; the start sees the object.
std::vector<std::string> small_run(const fs::path& knowledge, const fs::path& output) {
  return {VISATEC_CLI,  "run",   kPipeline,
          "--set",      "knowledge=" + knowledge.string(),
          "--set",      "output=" + output.string(),
          "--set",      "train_theta_to=30",
          "--set",      "train_phi_from=90",
          "--set",      "train_phi_to=180",
          "--set",      "train_step=30",
          "--set",      "start=[0.05, -0.03, 0.45, 3.14159265358979, 0, 0]",
          "--set",      "max_iterations=30"};
}

}  // namespace

TEST_CASE("the demonstrator trains, reaches the optimal view, and repeats its trajectory bit for bit") {
  const fs::path dir = visatec::test::scratch_folder("demonstrator");
  auto first = run_process(small_run(dir / "knowledge", dir / "first"));
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK(first.output.find("preparing with") != std::string::npos);
  CHECK(fs::exists(dir / "knowledge/power_socket/knowledge.yaml"));
  const auto rows = read_csv(dir / "first/demonstrator.csv");
  REQUIRE(rows.size() >= 4);
  const auto& last = rows.back();
  REQUIRE(last.size() == 31);
  CHECK(last[1] == "done");
  // Against the true object's optimal view: within a few millimetres and degrees.
  const double position_mm = std::stod(last[26]), angular_deg = std::stod(last[27]), roll_deg = std::stod(last[28]);
  CHECK(position_mm < 30.0);
  CHECK(angular_deg < 5.0);
  CHECK(roll_deg < 1.0);
  std::vector<std::string> states;
  for (const auto& row : rows)
    if (states.empty() || states.back() != row[1]) states.push_back(row[1]);
  CHECK(std::find(states.begin(), states.end(), "half_sphere") != states.end());

  // The base is reused, and the same parameters give the same CSV, bit for bit.
  auto second = run_process(small_run(dir / "knowledge", dir / "second"));
  INFO(second.output);
  REQUIRE(second.exit_code == 0);
  CHECK(second.output.find("preparing with") == std::string::npos);
  CHECK(visatec::test::read_file(dir / "first/demonstrator.csv") ==
        visatec::test::read_file(dir / "second/demonstrator.csv"));

  SECTION("a robot link that drops mid-run is one clear error, and the CSV keeps its rows") {
    Robotd robotd("0.2,-0.15,0.45,3.14159265358979,0,0");
    std::vector<std::string> argv = small_run(dir / "knowledge", dir / "dropped");
    argv.insert(argv.end(), {"--set", "backend=tcp", "--set", "connection=" + robotd.connection()});
    visatec::ProcessResult dropped;
    std::thread run([&] { dropped = run_process(argv); });
    const fs::path csv = dir / "dropped/demonstrator.csv";
    for (int i = 0; i < 600 && (!fs::exists(csv) || read_csv(csv).size() < 2); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    robotd.stop();
    run.join();
    INFO(dropped.output);
    CHECK(dropped.exit_code == 1);
    CHECK(dropped.output.find("visatec: error:") != std::string::npos);
    CHECK(dropped.output.find("robot") != std::string::npos);
    CHECK(read_csv(csv).size() >= 2);
  }
}
