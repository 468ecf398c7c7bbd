// The render pool: several povray runs at once give the same pixels as single
// renders, in input order, with progress up to the total; a failure is one
// error naming the scene and the view, and leaves no process or folder behind.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <numeric>
#include <optional>
#include <thread>

#include "sim_test_support.hpp"
#include "support/scratch_files.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/render_pool.hpp"
#include "visatec/sim/sim_error.hpp"

namespace fs = std::filesystem;
using namespace visatec;
using namespace std::chrono_literals;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

namespace {

const CameraModel kTiny = CameraModel::from_fov(64, 48, 50.0 * M_PI / 180.0);

// The power socket on black velvet, seen from around the upper half-sphere.
std::vector<Pose> socket_views(int count) {
  std::vector<Pose> poses;
  for (int i = 0; i < count; ++i) {
    const double phi = 2 * M_PI * i / count, theta = (10.0 + 6.0 * i) * M_PI / 180.0;
    const Eigen::Vector3d eye = 0.3 * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                                      std::cos(theta));
    poses.push_back(look_at(eye, {0, 0, 0.02}, 0.3 * i));
  }
  return poses;
}

sim::RenderOptions socket_options() {
  sim::RenderOptions options;
  options.antialias_depth = 2;
  options.declarations = {{"Background", 1}, {"Object", 1}};
  return options;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// TMPDIR points at a scratch folder while it lives, so that a test sees every
// temporary folder the renderer makes.
class PrivateTemporaryFolder {
 public:
  explicit PrivateTemporaryFolder(const std::string& name) : folder_(test::scratch_folder(name)) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old;
    ::setenv("TMPDIR", folder_.c_str(), 1);
  }
  ~PrivateTemporaryFolder() {
    if (old_) ::setenv("TMPDIR", old_->c_str(), 1);
    else ::unsetenv("TMPDIR");
  }
  bool empty() const { return fs::is_empty(folder_); }

 private:
  fs::path folder_;
  std::optional<std::string> old_;
};

// Gone or a zombie (killed, waiting for init to reap it), within a second.
bool process_ends(const std::string& pid) {
  for (int i = 0; i < 100; ++i) {
    std::ifstream stat("/proc/" + pid + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    const auto close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

fs::path script(const fs::path& folder, const std::string& name, const std::string& body) {
  const auto file = folder / name;
  std::ofstream(file) << "#!/bin/sh\n" << body;
  fs::permissions(file, fs::perms::owner_all);
  return file;
}

}  // namespace

TEST_CASE("pool views are bit-identical to single renders, in input order, with progress to the total",
          "[sim][pool]") {
  const auto poses = socket_views(5);
  const auto scene = scene_path("workplace.pov");
  // The references one at a time, each with povray's own thread count.
  std::vector<std::future<cv::Mat>> singles;
  for (const auto& pose : poses)
    singles.push_back(std::async(std::launch::async, [&, pose] { return sim::render(scene, kTiny, pose, socket_options()); }));

  sim::RenderPoolOptions options;
  options.processes = 2;
  options.views_per_process = 2;  // runs of 2, 2 and 1 views, one thread each
  options.render = socket_options();
  std::vector<std::pair<std::size_t, std::size_t>> reports;
  const auto caller = std::this_thread::get_id();
  bool same_thread = true;
  options.progress = [&](std::size_t done, std::size_t total) {
    reports.emplace_back(done, total);
    same_thread = same_thread && std::this_thread::get_id() == caller;
  };
  const auto images = sim::render_views(scene, kTiny, poses, options);
  REQUIRE(images.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat single = singles[i].get();
    CHECK(identical(images[i], single));
    if (i > 0) CHECK_FALSE(identical(images[i], images[i - 1]));  // the order means something
  }
  CHECK(cv::mean(images[0])[2] > 3);  // the red socket is there

  CHECK(same_thread);
  REQUIRE(reports.size() >= 2);
  CHECK(reports.front() == std::make_pair<std::size_t, std::size_t>(0, 5));
  CHECK(reports.back() == std::make_pair<std::size_t, std::size_t>(5, 5));
  for (std::size_t i = 1; i < reports.size(); ++i) CHECK(reports[i].first > reports[i - 1].first);

  // Automatic processes and batches give the same pixels again.
  sim::RenderPoolOptions automatic;
  automatic.render = socket_options();
  const auto again = sim::render_views(scene, kTiny, poses, automatic);
  for (std::size_t i = 0; i < poses.size(); ++i) CHECK(identical(again[i], images[i]));
  CHECK(sim::render_views(scene, kTiny, {}, automatic).empty());
}

TEST_CASE("automatic pool batches cover the views in shrinking runs", "[sim][pool]") {
  const auto sizes = sim::render_pool_batches(24, 4);
  CHECK(std::accumulate(sizes.begin(), sizes.end(), std::size_t(0)) == 24);
  CHECK(sizes.front() == 3);  // 24 / (2 x 4)
  CHECK(sizes.back() == 1);
  CHECK(std::is_sorted(sizes.rbegin(), sizes.rend()));
  CHECK(sim::render_pool_batches(7, 2, 3) == std::vector<std::size_t>{3, 3, 1});
  CHECK(sim::render_pool_batches(0, 4).empty());
  CHECK(sim::render_pool_batches(3, 0) == std::vector<std::size_t>{2, 1});  // 0 processes count as 1
}

TEST_CASE("a scene with a syntax error is one error naming the scene and the view, leaving no folder",
          "[sim][pool][errors]") {
  const auto folder = test::scratch_folder("sim/render_pool_syntax");
  const auto scene = test::write_file(folder / "broken.pov", "sphere { <0, 0, 0>, 1 pigment { colour rgb 1 }\n");
  PrivateTemporaryFolder temporary("sim/render_pool_syntax_tmp");
  sim::RenderPoolOptions options;
  options.processes = 2;
  options.views_per_process = 1;
  options.render = socket_options();
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(sim::render_views(scene, kTiny, socket_views(4), options),
                    Catch::Contains("render_views: view index") && Catch::Contains("of 4 views of scene " + scene.string()) &&
                        Catch::Contains("Parse Error"));
  CHECK(std::chrono::steady_clock::now() - start < 10s);
  CHECK(temporary.empty());

  options.processes = -1;
  CHECK_THROWS_WITH(sim::render_views(scene_path("workplace.pov"), kTiny, socket_views(1), options),
                    Catch::Contains("processes must be 0"));
}

TEST_CASE("a missing povray is one error naming the scene, the view and the program", "[sim][pool][errors]") {
  PrivateTemporaryFolder temporary("sim/render_pool_missing_tmp");
  sim::RenderPoolOptions options;
  options.processes = 3;
  options.render.povray = "/nonexistent/bin/povray";
  const auto scene = scene_path("workplace.pov");
  CHECK_THROWS_WITH(sim::render_views(scene, kTiny, socket_views(6), options),
                    Catch::Contains("view index") && Catch::Contains("of 6 views of scene " + scene.string()) &&
                        Catch::Contains("cannot start '/nonexistent/bin/povray'"));
  CHECK(temporary.empty());
}

TEST_CASE("one dying povray stops the pool: the running ones are killed with their children", "[sim][pool][errors]") {
  const auto folder = test::scratch_folder("sim/render_pool_dying");
  fs::create_directories(folder / "pids");
  // The first run to start dies after a moment; the others hang in a child
  // of their own, whose pid they leave behind.
  const auto povray = script(folder, "povray",
                             "if mkdir '" + (folder / "first").string() + "' 2>/dev/null; then\n"
                             "  sleep 0.5; echo 'it broke' >&2; exit 3\nfi\n"
                             "sleep 30 &\necho $! > '" + (folder / "pids").string() + "/'$$\nwait\n");
  PrivateTemporaryFolder temporary("sim/render_pool_dying_tmp");
  sim::RenderPoolOptions options;
  options.processes = 3;
  options.views_per_process = 1;
  options.render.povray = povray;
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(sim::render_views(scene_path("workplace.pov"), kTiny, socket_views(6), options),
                    Catch::Contains("view index") && Catch::Contains("exit status 3") && Catch::Contains("it broke"));
  CHECK(std::chrono::steady_clock::now() - start < 3s);
  CHECK(temporary.empty());
  std::size_t hanging = 0;
  for (const auto& entry : fs::directory_iterator(folder / "pids")) {
    ++hanging;
    CHECK(process_ends(test::read_file(entry.path()).substr(0, test::read_file(entry.path()).find('\n'))));
  }
  CHECK(hanging == 2);  // no new run started after the failure
}

TEST_CASE("a povray past the timeout fails the pool with the view it was on", "[sim][pool][errors]") {
  const auto folder = test::scratch_folder("sim/render_pool_timeout");
  const auto povray = script(folder, "povray", "sleep 30\n");
  PrivateTemporaryFolder temporary("sim/render_pool_timeout_tmp");
  sim::RenderPoolOptions options;
  options.processes = 2;
  options.views_per_process = 2;
  options.render.povray = povray;
  options.render.timeout = 1s;
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(sim::render_views(scene_path("workplace.pov"), kTiny, socket_views(4), options),
                    Catch::Contains("render_views: view index 0 of 4") ||
                        Catch::Contains("render_views: view index 2 of 4"));
  CHECK(std::chrono::steady_clock::now() - start < 3s);
  CHECK(temporary.empty());
}
