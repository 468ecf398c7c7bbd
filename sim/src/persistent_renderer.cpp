#include "visatec/sim/persistent_renderer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <future>
#include <sstream>
#include <iterator>
#include <thread>

#include <spdlog/spdlog.h>

#include "povray_invocation.hpp"
#include "visatec/engine/process.hpp"
#include "visatec/sim/ppm_image.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/sim_error.hpp"
#include "visatec/sim/temporary_directory.hpp"

extern char** environ;

namespace visatec::sim {
namespace {

// The animation's last frame; a process that gets there is replaced. Six
// digits, so POV-Ray names frame N view<N, 6 digits>.ppm.
constexpr std::int64_t kLastFrame = 999999;

// The scene POV-Ray runs: frame N says it is ready (ready_N: POV-Ray spends
// most of its time between frames before this point, and does it while the
// caller works on the last image), waits for frame_N.inc, then renders it
// with the user scene. The wait is bounded, so that a povray whose parent
// died while it was running (not stopped) ends instead of spinning for ever:
// 1e6 rounds took 39 s at load 9 on 2 cores (file_exists is several stats),
// while povray normally spins a millisecond before the watcher stops it.
std::string wrapper_scene(const std::filesystem::path& folder, const std::filesystem::path& scene_file) {
  const std::string dir = detail::sdl_path(folder);
  return "#version 3.7;\n"
         "#declare VisatecViewFile = concat(\"" + dir + "/ready_\", str(frame_number, 0, 0));\n"
         "#fopen VisatecReady VisatecViewFile write\n"
         "#fclose VisatecReady\n"
         "#declare VisatecViewFile = concat(\"" + dir + "/frame_\", str(frame_number, 0, 0), \".inc\");\n"
         "#declare VisatecWait = 0;\n"
         "#while (!file_exists(VisatecViewFile))\n"
         "  #declare VisatecWait = VisatecWait + 1;\n"
         "  #if (VisatecWait > 1000000) #error \"visatec: no view came (the program that started povray is gone)\" #end\n"
         "#end\n"
         "#undef VisatecWait\n"
         "#include VisatecViewFile\n"
         "#undef VisatecViewFile\n"
         "#include \"" + detail::sdl_path(scene_file) + "\"\n";
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "ended (wait status " + std::to_string(status) + ")";
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string frame_image_name(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "view%06lld.ppm", static_cast<long long>(frame));
  return name;
}

}  // namespace

PersistentRenderer::PersistentRenderer(const std::filesystem::path& scene, const RenderOptions& options)
    : scene_file_(detail::checked_scene(scene)), options_(options) {
  detail::sdl_path(scene_file_);
}

PersistentRenderer::~PersistentRenderer() { stop(); }

void PersistentRenderer::start(const CameraModel& ideal_camera) {
  folder_ = std::make_unique<TemporaryDirectory>("visatec-sim-persistent-");
  if (options_.keep_temporary_files) {
    folder_->keep();
    spdlog::info("sim: persistent render folder {} is kept", folder_->path().string());
  }
  const auto& dir = folder_->path();
  detail::write_povray_config(dir, scene_file_);
  detail::write_text(dir / "main.pov", wrapper_scene(dir, scene_file_));
  std::vector<std::string> argv =
      detail::povray_arguments(dir / "main.pov", dir / "view.ppm", scene_file_, ideal_camera, options_);
  // clock stays 0 in every frame, as in a single render.
  for (const char* a : {"+KFI0", "+KFF999999", "+KI0", "+KF0"}) argv.push_back(a);

  const std::string log = (dir / "povray.log").string();
  const std::string directory = dir.string();
  std::vector<std::string> environment;
  for (char** entry = environ; entry && *entry; ++entry)
    if (std::strncmp(*entry, "HOME=", 5) != 0) environment.emplace_back(*entry);
  environment.push_back("HOME=" + directory);  // its povray.conf
  std::vector<char*> args, env;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  for (auto& e : environment) env.push_back(e.data());
  env.push_back(nullptr);
  const std::string program = options_.povray.string();
  std::string executable = program;
  if (program.find('/') == std::string::npos) {
    executable.clear();
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string d; std::getline(dirs, d, ':') && executable.empty();) {
      const std::string candidate = (d.empty() ? "." : d) + "/" + program;
      if (::access(candidate.c_str(), X_OK) == 0) executable = candidate;
    }
    if (executable.empty()) {
      folder_.reset();
      throw SimError("cannot start '" + program + "': not found in PATH");
    }
  }

  // povray is forked by a thread of its own that lives until povray is
  // reaped: PR_SET_PDEATHSIG kills povray when that thread ends, so also when
  // this program dies without its destructors (a stopped povray would
  // otherwise stay). An exec failure comes back through a close-on-exec pipe.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw SimError(std::string("cannot start povray: pipe: ") + std::strerror(errno));
  std::promise<std::pair<pid_t, int>> forked;  // pid, or -1 and errno
  auto forked_pid = forked.get_future();
  owner_cancel_ = false;
  const pid_t parent = ::getpid();
  owner_ = std::thread([&, parent] {
    const pid_t child = ::fork();
    if (child == 0) {
      // Only async-signal-safe calls until exec.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      ::setpgid(0, 0);  // its own process group, so that stop signals reach anything it started
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      struct sigaction default_action {};
      default_action.sa_handler = SIG_DFL;
      for (int sig : {SIGPIPE, SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGCHLD}) ::sigaction(sig, &default_action, nullptr);
      const int in = ::open("/dev/null", O_RDONLY);
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
      if (in < 0 || out < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
          ::dup2(out, STDERR_FILENO) < 0 || ::chdir(directory.c_str()) != 0) {
        const int e = errno;
        (void)!::write(report[1], &e, sizeof e);
        ::_exit(127);
      }
      ::execve(executable.c_str(), args.data(), env.data());
      const int e = errno;
      (void)!::write(report[1], &e, sizeof e);
      ::_exit(127);
    }
    forked.set_value({child, errno});
    while (!owner_cancel_) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  });
  const auto [pid, fork_error] = forked_pid.get();
  ::close(report[1]);
  int exec_error = 0;
  const ssize_t got = pid > 0 ? ::read(report[0], &exec_error, sizeof exec_error) : 0;
  ::close(report[0]);
  if (pid <= 0 || got > 0) {
    if (pid > 0)
      while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    owner_cancel_ = true;
    owner_.join();
    folder_.reset();
    throw SimError("cannot start '" + program + "': " + std::strerror(pid <= 0 ? fork_error : exec_error));
  }
  pid_ = pid;
  width_ = ideal_camera.width;
  height_ = ideal_camera.height;
  frame_ = 0;
  spdlog::debug("sim: persistent povray {} for {} in {}", pid_, scene_file_.string(), directory);
}

void PersistentRenderer::stop_watching() {
  if (!watcher_.joinable()) return;
  watcher_cancel_ = true;
  watcher_.join();
}

void PersistentRenderer::stop() {
  stop_watching();
  stopped_at_.reset();
  if (pid_ > 0) {
    ::kill(-pid_, SIGTERM);  // its process group: anything it started, too
    ::kill(-pid_, SIGCONT);  // a stopped process acts on SIGTERM only when it runs
    int status = 0;
    // POV-Ray takes up to ~1.5 s to act on SIGTERM in the wait loop; it has
    // nothing to save, so it gets 0.25 s.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
    pid_t done = 0;
    while ((done = ::waitpid(pid_, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (done == 0) {
      ::kill(-pid_, SIGKILL);
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
    pid_ = -1;
  }
  if (owner_.joinable()) {
    owner_cancel_ = true;
    owner_.join();
  }
  frame_ = 0;
  folder_.reset();
}

void PersistentRenderer::fail(const std::string& why) {
  std::string log;
  if (folder_) log = output_tail(read_text(folder_->path() / "povray.log"));
  stop();
  throw SimError("povray (" + options_.povray.string() + ") on " + scene_file_.string() + " " + why +
                 (log.empty() ? "" : ":\n" + log));
}

cv::Mat PersistentRenderer::render(const CameraModel& camera, const Pose& wMc) {
  detail::check_render_request(camera, options_);
  const CameraModel ideal = ideal_camera_for(camera);
  return apply_distortion(render_ideal(ideal, wMc), ideal, camera);
}

cv::Mat PersistentRenderer::render_ideal(const CameraModel& ideal_camera, const Pose& wMc) {
  stop_watching();
  const bool stopped_long = stopped_at_ && std::chrono::steady_clock::now() - *stopped_at_ > kLongestStop;
  if (pid_ > 0 && (ideal_camera.width != width_ || ideal_camera.height != height_ || frame_ > kLastFrame ||
                   stopped_long))
    stop();
  if (pid_ <= 0) start(ideal_camera);
  const auto& dir = folder_->path();
  const std::int64_t frame = frame_;
  const auto view_file = dir / ("frame_" + std::to_string(frame) + ".inc");
  const auto image_file = dir / frame_image_name(frame);
  // Written under another name and renamed, so that povray never includes half a file.
  const auto partial = dir / ("frame_" + std::to_string(frame) + ".partial");
  detail::write_text(partial, view_include(ideal_camera, {wMc}, options_));
  std::filesystem::rename(partial, view_file);
  ::kill(-pid_, SIGCONT);  // when the watcher stopped it

  const std::uintmax_t raster_bytes = std::uintmax_t(ideal_camera.width) * ideal_camera.height * 3;
  const auto deadline = std::chrono::steady_clock::now() + options_.timeout;
  cv::Mat image;
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      fail(exit_text(status) + " at view " + std::to_string(frame));
    }
    std::error_code error;
    const auto size = std::filesystem::file_size(image_file, error);
    // POV-Ray writes the file after the frame; it is complete once the
    // raster is all there (header plus width x height x 3 bytes).
    if (!error && size > raster_bytes) {
      try {
        image = read_ppm(image_file);
        if (image.type() == CV_8UC3 && image.cols == ideal_camera.width && image.rows == ideal_camera.height) break;
      } catch (const SimError&) {
        // still being written
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid_, SIGKILL);
      fail("gave no image for view " + std::to_string(frame) + " within " +
           std::to_string(options_.timeout.count()) + " s (killed)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::error_code ignored;
  std::filesystem::remove(view_file, ignored);
  std::filesystem::remove(image_file, ignored);
  std::filesystem::remove(dir / ("ready_" + std::to_string(frame)), ignored);
  // povray goes on to the next frame's wait loop; once there it would spin
  // until the next view, so the watcher stops it (SIGSTOP) when it says it is ready.
  watcher_cancel_ = false;
  stopped_at_.reset();
  watcher_ = std::thread([this, ready = dir / ("ready_" + std::to_string(frame + 1)), pid = pid_] {
    std::error_code error;
    while (!watcher_cancel_) {
      if (std::filesystem::exists(ready, error)) {
        ::kill(-pid, SIGSTOP);
        stopped_at_ = std::chrono::steady_clock::now();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::filesystem::resize_file(dir / "povray.log", 0, ignored);  // it holds one view's output at most
  ++frame_;
  return image;
}

}  // namespace visatec::sim
