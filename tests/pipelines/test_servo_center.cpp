// pipelines/servo_center.yaml end to end: from random start positions the loop
// finds the power socket and centres it to 1 px within 15 iterations, and the
// run through `visatec robotd` over TCP follows the same trajectory as the
// in-process sim backend.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "support/scratch_files.hpp"
#include "support/process_helpers.hpp"
#include "support/robotd_process.hpp"
#include "visatec/engine/formats/pose.hpp"

namespace fs = std::filesystem;
using visatec::test::Robotd;
using visatec::test::run_process;

namespace {

const std::string kPipeline = std::string(VISATEC_SOURCE_DIR) + "/pipelines/servo_center.yaml";

struct Row {
  int iteration = 0;
  std::string state;
  std::array<double, 6> tool{};
  bool found = false;
  double u = 0, v = 0, error = -1;
};

std::vector<Row> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    REQUIRE(cells.size() == 14);
    Row r;
    r.iteration = std::stoi(cells[0]);
    r.state = cells[1];
    for (int i = 0; i < 6; ++i) r.tool[std::size_t(i)] = std::stod(cells[std::size_t(2 + i)]);
    r.found = cells[8] == "1";
    r.u = std::stod(cells[9]);
    r.v = std::stod(cells[10]);
    r.error = std::stod(cells[13]);
    rows.push_back(r);
  }
  return rows;
}

std::string start_pose(double x, double y) {
  std::ostringstream s;
  s.precision(17);
  s << "start=[" << x << ", " << y << ", 0.45, 3.14159265358979, 0, 0]";
  return s.str();
}

fs::path scratch(const std::string& name) { return visatec::test::scratch_folder(name); }

// "servo_center.yaml:LINE:COL" of the value after the first line starting with `key` in the pipeline.
std::string location_of(const std::string& key) {
  std::ifstream in(kPipeline);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind(key, 0) != 0) continue;
    const auto value = line.find_first_not_of(' ', key.size());
    return "servo_center.yaml:" + std::to_string(number) + ":" + std::to_string(value + 1);
  }
  FAIL("no " << key << " in the pipeline");
  return {};
}

}  // namespace

TEST_CASE("visatec validate reports servo_center's refused parameters at their line in the pipeline") {
  auto ok = run_process({VISATEC_CLI, "validate", kPipeline});
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  auto bad = run_process({VISATEC_CLI, "validate", kPipeline, "--set", "backend=tcp", "--set",
                          "scene=/nonexistent/workplace.pov"});
  INFO(bad.output);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Catch::Contains(location_of("      backend:") +
                                         ": error: node 'robot' (robot.Robot): parameter 'backend': robot backend "
                                         "'tcp' needs a connection (host:port)"));
  CHECK_THAT(bad.output, Catch::Contains(location_of("      scene:") +
                                         ": error: node 'camera' (camera.Sim): parameter 'scene': scene file "
                                         "/nonexistent/workplace.pov does not exist"));
  // The object is named once, for camera.Sim's `object`; a name that is no sim object is refused there.
  auto teapot = run_process({VISATEC_CLI, "validate", kPipeline, "--set", "object=teapot"});
  INFO(teapot.output);
  CHECK(teapot.exit_code == 2);
  CHECK_THAT(teapot.output, Catch::Contains(location_of("      object:") +
                                            ": error: node 'camera' (camera.Sim): parameter 'object': 'teapot' is no "
                                            "sim object (known: power_socket, motor_housing, milk_carton)"));
  // A parameter refused on its own is reported alone: the node's rules would see a default in its place.
  auto short_pose = run_process({VISATEC_CLI, "validate", kPipeline, "--set", "start=[0, 0, 0.45]"});
  INFO(short_pose.output);
  CHECK(short_pose.exit_code == 2);
  CHECK_THAT(short_pose.output, Catch::Contains(location_of("      start_pose:") + ": error: node 'robot'") &&
                                    Catch::Contains("needs 6 numbers, got 3"));
}

TEST_CASE("servo_center centres the object to 1 px within 15 iterations from 10 random starts") {
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> coordinate(-0.25, 0.25);
  for (int run = 0; run < 10; ++run) {
    const double x = coordinate(random), y = coordinate(random);
    const fs::path out = scratch("servo_center_" + std::to_string(run));
    auto r = run_process({VISATEC_CLI, "run", kPipeline, "--set", start_pose(x, y), "--set",
                          "seed=" + std::to_string(run + 1), "--set", "output=" + out.string()});
    INFO("run " << run << " from (" << x << ", " << y << ")\n" << r.output);
    REQUIRE(r.exit_code == 0);
    const auto rows = read_csv(out / "servo.csv");
    REQUIRE(!rows.empty());
    CHECK(rows.size() <= 15);
    CHECK(rows.back().found);
    CHECK(rows.back().error >= 0);
    CHECK(rows.back().error <= 1.0);
    CHECK(fs::exists(out / "servo_error.png"));
    // Ground truth: the socket's centre (0.08, -0.05) lies under the final
    // camera's principal point (the camera sits 3 cm, -2 cm off the tool axis;
    // hand_eye in the pipeline), to within the blob-centroid bias of a few mm.
    const visatec::Pose wMt = visatec::Pose::from_array(rows.back().tool);
    const visatec::Pose tMc = visatec::Pose::from_array({0.03, -0.02, 0.06, 0, 0, 0.05});
    const Eigen::Vector3d camera = (wMt * tMc).translation;
    CHECK(std::hypot(camera.x() - 0.08, camera.y() + 0.05) < 0.01);
  }
}

TEST_CASE("servo_center through visatec robotd over TCP follows the sim backend's trajectory") {
  const double x = -0.17, y = 0.21;
  const fs::path sim_out = scratch("servo_center_sim");
  auto sim = run_process({VISATEC_CLI, "run", kPipeline, "--set", start_pose(x, y), "--set", "seed=4", "--set",
                          "output=" + sim_out.string()});
  INFO(sim.output);
  REQUIRE(sim.exit_code == 0);

  std::ostringstream start;
  start.precision(17);
  start << x << "," << y << ",0.45,3.14159265358979,0,0";
  Robotd robotd(start.str());
  const fs::path tcp_out = scratch("servo_center_tcp");
  auto tcp = run_process({VISATEC_CLI, "run", kPipeline, "--set", "backend=tcp", "--set",
                          "connection=" + robotd.connection(), "--set", "seed=4", "--set",
                          "output=" + tcp_out.string()});
  INFO(tcp.output);
  REQUIRE(tcp.exit_code == 0);

  const auto a = read_csv(sim_out / "servo.csv");
  const auto b = read_csv(tcp_out / "servo.csv");
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("iteration " << i);
    CHECK(a[i].state == b[i].state);
    for (std::size_t k = 0; k < 6; ++k) CHECK(a[i].tool[k] == Approx(b[i].tool[k]).margin(1e-9));
    CHECK(a[i].u == Approx(b[i].u).margin(1e-6));
    CHECK(a[i].error == Approx(b[i].error).margin(1e-6));
  }
  CHECK(a.back().error <= 1.0);
}
