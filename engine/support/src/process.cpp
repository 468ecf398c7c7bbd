#include "visatec/engine/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>

extern char** environ;

namespace visatec {
namespace {

using Clock = std::chrono::steady_clock;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

struct Pipe {
  Fd read, write;
};

// Close-on-exec, so that a program started meanwhile from another thread does
// not inherit a write end and keep our reader waiting for its end of file.
Pipe make_pipe(const std::string& name) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw ProcessError("cannot start " + name + ": no pipe for its output: " + std::strerror(errno));
  return {Fd(fds[0]), Fd(fds[1])};
}

// Frees posix_spawn's attribute structures on every path out.
struct SpawnActions {
  posix_spawn_file_actions_t value;
  SpawnActions() { posix_spawn_file_actions_init(&value); }
  ~SpawnActions() { posix_spawn_file_actions_destroy(&value); }
};
struct SpawnAttributes {
  posix_spawnattr_t value;
  SpawnAttributes() { posix_spawnattr_init(&value); }
  ~SpawnAttributes() { posix_spawnattr_destroy(&value); }
};

std::vector<std::string> merged_environment(const std::vector<std::pair<std::string, std::string>>& additions) {
  std::vector<std::string> result;
  for (char** entry = environ; entry && *entry; ++entry) {
    const std::string text(*entry);
    const std::string name = text.substr(0, text.find('='));
    const bool replaced = std::any_of(additions.begin(), additions.end(), [&](const auto& a) { return a.first == name; });
    if (!replaced) result.push_back(text);
  }
  for (const auto& [name, value] : additions) result.push_back(name + "=" + value);
  return result;
}

std::string seconds_text(std::chrono::milliseconds duration) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g s", double(duration.count()) / 1000.0);
  return buffer;
}

// ": <the last lines it wrote>", or "" when it wrote nothing.
std::string what_it_wrote(const std::string& error_output, const std::string& output) {
  const std::string& text = error_output.find_first_not_of(" \t\r\n") != std::string::npos ? error_output : output;
  const std::string tail = output_tail(text);
  return tail.empty() ? "" : ":\n" + tail;
}

}  // namespace

std::string output_tail(const std::string& text, std::size_t max_bytes) {
  std::string tail = text;
  if (tail.size() > max_bytes) {
    std::size_t start = tail.size() - max_bytes;
    const std::size_t line = tail.find('\n', start);
    if (line != std::string::npos && line - start < 200) start = line + 1;
    tail = "..." + tail.substr(start);
  }
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r' || tail.back() == ' ')) tail.pop_back();
  return tail;
}

ProcessResult run_process(const ProcessOptions& options) {
  if (options.argv.empty() || options.argv[0].empty()) throw ProcessError("run_process: no program to run");
  const std::string& program = options.argv[0];
  const std::string name = "'" + program + "'";
  const std::string directory = options.working_directory.string();
  if (!directory.empty()) {
    std::error_code error;
    if (!std::filesystem::is_directory(options.working_directory, error))
      throw ProcessError("cannot start " + name + ": its working directory " + directory + " does not exist");
  }

  Pipe out = make_pipe(name);
  std::optional<Pipe> err;
  if (!options.merge_stderr) err = make_pipe(name);

  SpawnActions actions;
  posix_spawn_file_actions_addopen(&actions.value, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions.value, out.write.get(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions.value, err ? err->write.get() : out.write.get(), STDERR_FILENO);
  if (!directory.empty()) posix_spawn_file_actions_addchdir_np(&actions.value, directory.c_str());

  // Its own process group, so that a timeout kills what it started as well.
  // Signals this process ignores or blocks (the CLI's SIGINT handling, say)
  // are back to normal in the program.
  SpawnAttributes attributes;
  sigset_t no_signals, defaults;
  sigemptyset(&no_signals);
  sigemptyset(&defaults);
  for (int sig : {SIGPIPE, SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGCHLD}) sigaddset(&defaults, sig);
  posix_spawnattr_setflags(&attributes.value, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attributes.value, 0);
  posix_spawnattr_setsigmask(&attributes.value, &no_signals);
  posix_spawnattr_setsigdefault(&attributes.value, &defaults);

  std::vector<char*> args;
  for (const auto& a : options.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto environment = merged_environment(options.environment);
  std::vector<char*> env;
  for (const auto& e : environment) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);

  const auto start = Clock::now();
  pid_t pid = -1;
  // glibc reports a failed chdir or exec (no such file, not executable) as the return value.
  const bool in_path = program.find('/') == std::string::npos;
  const int spawned =
      in_path ? posix_spawnp(&pid, program.c_str(), &actions.value, &attributes.value, args.data(), env.data())
              : posix_spawn(&pid, program.c_str(), &actions.value, &attributes.value, args.data(), env.data());
  if (spawned != 0) {
    if (spawned == ENOENT && in_path) throw ProcessError("cannot start " + name + ": not found in PATH");
    throw ProcessError("cannot start " + name + ": " + std::strerror(spawned));
  }
  out.write.reset();
  if (err) err->write.reset();

  ProcessResult result;
  int status = 0;
  struct rusage usage {};
  bool reaped = false;
  const auto reap = [&](int flags) {
    for (;;) {
      const pid_t done = ::wait4(pid, &status, flags, &usage);
      if (done == pid) return reaped = true;
      if (done == 0) return false;
      if (errno != EINTR) throw ProcessError("lost track of " + name + ": " + std::strerror(errno));
    }
  };
  const bool limited = options.timeout.count() > 0;
  const Clock::time_point deadline = limited ? start + options.timeout : Clock::time_point::max();
  const auto kill_group = [&] {
    ::kill(-pid, SIGKILL);
    ::kill(pid, SIGKILL);
    if (!reaped) reap(0);
  };
  const auto kill_for_timeout = [&] {
    kill_group();
    throw ProcessError(name + " did not finish within " + seconds_text(options.timeout) + " and was killed" +
                       what_it_wrote(result.error_output, result.output));
  };
  const auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };
  const auto kill_for_cancel = [&] {
    kill_group();
    throw ProcessError(name + " was cancelled and killed");
  };

  std::array<pollfd, 2> fds{};
  std::array<std::string*, 2> targets{&result.output, &result.error_output};
  fds[0] = {out.read.get(), POLLIN, 0};
  fds[1] = {err ? err->read.get() : -1, POLLIN, 0};
  int open = err ? 2 : 1;
  std::array<char, 65536> buffer;
  const auto read_from = [&](std::size_t i) {
    const ssize_t n = ::read(fds[i].fd, buffer.data(), buffer.size());
    if (n > 0) {
      targets[i]->append(buffer.data(), std::size_t(n));
      return true;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return false;
    fds[i].fd = -1;  // end of file: poll skips negative descriptors
    --open;
    return false;
  };

  while (open > 0) {
    if (cancelled()) kill_for_cancel();
    int wait_ms = 100;
    if (limited) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) kill_for_timeout();
      wait_ms = int(std::min<long long>(wait_ms, left));
    }
    const int ready = ::poll(fds.data(), fds.size(), wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      ::kill(-pid, SIGKILL);
      reap(0);
      throw ProcessError("lost track of the output of " + name + ": " + std::strerror(errno));
    }
    for (std::size_t i = 0; i < fds.size(); ++i)
      if (fds[i].fd >= 0 && fds[i].revents != 0) read_from(i);
    // Quiet for a while: it may have exited while a program it started still
    // holds the pipes open. Take what is there and stop waiting for more.
    if (ready == 0 && reap(WNOHANG)) {
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if (fds[i].fd < 0) continue;
        ::fcntl(fds[i].fd, F_SETFL, ::fcntl(fds[i].fd, F_GETFL) | O_NONBLOCK);
        while (fds[i].fd >= 0 && read_from(i)) {
        }
      }
      break;
    }
  }
  if (!reaped) {
    if (!limited && !options.cancel) {
      reap(0);
    } else {
      auto pause = std::chrono::milliseconds(1);
      while (!reap(WNOHANG)) {
        if (Clock::now() >= deadline) kill_for_timeout();
        if (cancelled()) kill_for_cancel();
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::milliseconds(20));
      }
    }
  }

  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.cpu_seconds = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                       1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
    if (result.exit_code != 0 && options.check_exit_status)
      throw ProcessError(name + " exited with status " + std::to_string(result.exit_code) +
                         what_it_wrote(result.error_output, result.output));
  } else if (WIFSIGNALED(status)) {
    result.exit_code = 128 + WTERMSIG(status);
    if (options.check_exit_status)
      throw ProcessError(name + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                         ::strsignal(WTERMSIG(status)) + ")" + what_it_wrote(result.error_output, result.output));
  }
  return result;
}

}  // namespace visatec
