// The persistent renderer: the same images as sim::render from one povray
// process, clear errors for a dying or hanging povray, nothing left behind.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "sim_test_support.hpp"
#include "visatec/sim/persistent_renderer.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/sim_error.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::look_at;
using visatec::sim::testing::scene_path;

namespace {

const CameraModel kTiny = CameraModel::from_fov(80, 60, 60.0 * M_PI / 180.0);

sim::RenderOptions tiny_options() {
  sim::RenderOptions options;
  options.antialias_depth = 2;
  options.declarations = {{"Background", 4}, {"Object", 2}, {"Clutter", 1}};
  options.timeout = std::chrono::seconds(60);
  return options;
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

TEST_CASE("the persistent renderer gives sim::render's images from one process", "[sim][persistent]") {
  const auto options = tiny_options();
  const std::vector<Pose> poses = {look_at({0.0, -0.3, 0.35}, {0, 0, 0.02}),
                                   look_at({0.2, 0.15, 0.3}, {0, 0, 0}, 0.4),
                                   look_at({-0.15, -0.2, 0.25}, {0.02, 0, 0}, -0.3)};
  sim::PersistentRenderer renderer(scene_path("workplace.pov"), options);
  pid_t pid = -1;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat persistent = renderer.render(kTiny, poses[i]);
    if (i == 0) pid = renderer.process_id();
    const cv::Mat single = sim::render(scene_path("workplace.pov"), kTiny, poses[i], options);
    REQUIRE(persistent.size() == single.size());
    REQUIRE(persistent.type() == CV_8UC3);
    CHECK(cv::norm(persistent, single, cv::NORM_INF) == 0);  // bit for bit
    CHECK(cv::mean(persistent)[1] > 5);
  }
  CHECK(renderer.process_id() == pid);
  CHECK(renderer.views_in_process() == 3);
}

namespace {
// A persistent renderer of the workplace that has rendered one tiny view.
struct OneViewRendered {
  static sim::RenderOptions options() {
    auto o = tiny_options();
    o.antialias_depth = 0;
    return o;
  }
  const Pose pose = look_at({0.0, -0.3, 0.35}, {0, 0, 0.02});
  sim::PersistentRenderer renderer{scene_path("workplace.pov"), options()};
  const cv::Mat before = renderer.render(kTiny, pose);
  const pid_t pid = renderer.process_id();
};
}  // namespace

TEST_CASE_METHOD(OneViewRendered, "a killed povray is one clear error and the next view starts a new one",
                 "[sim][persistent][errors]") {
  REQUIRE(pid > 0);
  REQUIRE(::kill(pid, SIGKILL) == 0);
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(renderer.render(kTiny, pose), Catch::Contains("killed by signal 9") &&
                                                      Catch::Contains("workplace.pov") && Catch::Contains("view 1"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));
  CHECK(renderer.process_id() == -1);
  CHECK_FALSE(process_exists(pid));  // reaped, no zombie
  const cv::Mat after = renderer.render(kTiny, pose);
  CHECK(renderer.process_id() != pid);
  CHECK(cv::norm(before, after, cv::NORM_INF) == 0);
}

TEST_CASE_METHOD(OneViewRendered, "a view asked for long after povray was stopped comes from a new povray, the same image",
                 "[sim][persistent]") {
  REQUIRE(pid > 0);
  // Stopped in its wait loop by now; a POV-Ray stopped 20 s there aborted.
  std::this_thread::sleep_for(sim::PersistentRenderer::kLongestStop + std::chrono::seconds(1));
  const cv::Mat after = renderer.render(kTiny, pose);
  CHECK(renderer.process_id() != pid);
  CHECK(renderer.views_in_process() == 1);
  CHECK_FALSE(process_exists(pid));  // the old one ended and was reaped
  CHECK(cv::norm(before, after, cv::NORM_INF) == 0);
}

TEST_CASE("a hanging or failing scene in the persistent renderer is a clear error", "[sim][persistent][errors]") {
  sim::TemporaryDirectory folder;
  const auto endless = folder.path() / "endless.pov";
  std::ofstream(endless) << "#while (1) #end\n";
  auto options = tiny_options();
  options.timeout = std::chrono::seconds(1);
  const Pose pose = look_at({0.0, -0.3, 0.35}, {0, 0, 0.02});
  sim::PersistentRenderer hanging(endless, options);
  CHECK_THROWS_WITH(hanging.render(kTiny, pose), Catch::Contains("no image for view 0 within 1 s"));
  CHECK(hanging.process_id() == -1);

  const auto broken = folder.path() / "broken.pov";
  std::ofstream(broken) << "sphere { <0, 0, 0>, 1 pigment { colour rgb 1 }\n";  // unclosed brace
  // Its own timeout: at load 19 povray took over 1 s to start and report the parse error.
  sim::PersistentRenderer failing(broken, tiny_options());
  CHECK_THROWS_WITH(failing.render(kTiny, pose), Catch::Contains("exited with status") && Catch::Contains("Parse Error"));
  CHECK_THROWS_WITH(sim::PersistentRenderer(folder.path() / "absent.pov"), Catch::Contains("does not exist"));
  options.povray = "/nonexistent/bin/povray";
  sim::PersistentRenderer missing(endless, options);
  CHECK_THROWS_WITH(missing.render(kTiny, pose), Catch::Contains("cannot start '/nonexistent/bin/povray'"));
}

TEST_CASE("the persistent renderer's destructor ends povray and removes its folder", "[sim][persistent]") {
  auto options = tiny_options();
  options.antialias_depth = 0;
  pid_t pid = -1;
  std::filesystem::path folder;
  {
    sim::PersistentRenderer renderer(scene_path("workplace.pov"), options);
    renderer.render(kTiny, look_at({0.0, -0.3, 0.35}, {0, 0, 0.02}));
    pid = renderer.process_id();
    REQUIRE(pid > 0);
    folder = std::filesystem::read_symlink("/proc/" + std::to_string(pid) + "/cwd");
    CHECK(std::filesystem::is_directory(folder));
  }
  CHECK_FALSE(process_exists(pid));
  CHECK_FALSE(std::filesystem::exists(folder));
}

TEST_CASE("a program that dies without its destructors takes its persistent povray along", "[sim][persistent]") {
  int pid_pipe[2];
  REQUIRE(::pipe(pid_pipe) == 0);
  const pid_t program = ::fork();
  REQUIRE(program >= 0);
  if (program == 0) {
    auto options = tiny_options();
    options.antialias_depth = 0;
    auto* renderer = new sim::PersistentRenderer(scene_path("workplace.pov"), options);
    renderer->render(kTiny, look_at({0.0, -0.3, 0.35}, {0, 0, 0.02}));
    const pid_t povray = renderer->process_id();
    (void)!::write(pid_pipe[1], &povray, sizeof povray);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // povray waits for the next view, stopped
    ::_exit(0);  // no destructors
  }
  ::close(pid_pipe[1]);
  pid_t povray = -1;
  REQUIRE(::read(pid_pipe[0], &povray, sizeof povray) == sizeof povray);
  ::close(pid_pipe[0]);
  REQUIRE(::waitpid(program, nullptr, 0) == program);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  // The povray is no child of this process: gone (or a zombie until init reaps it) is what counts.
  const auto running = [&] {
    std::ifstream stat("/proc/" + std::to_string(povray) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    return !text.empty() && text.substr(text.rfind(')') + 2, 1) != "Z";
  };
  while (running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  CHECK_FALSE(running());
}
