// visatec-robot-soak: the closed loop under random link faults. pipelines/
// servo_center.yaml runs again and again (`visatec run` child processes)
// against one `visatec robotd` per link (TCP, then a pty) that injects drop,
// split, garbage, slow and miss-heartbeat faults at random from a seed, until
// the runs have made the asked number of servo iterations. After every run it
// checks that the client ended well or in one clear robot error within its
// timeouts, that the CSV holds a complete row for every iteration made (and
// each row a pose the controller really reached), and that robotd's executed
// motions stay in the workspace and within the step limits. robotd's memory
// and open files are measured at the start and the end, the client's early in
// a run and at its end. Out of CI; a short run is a ctest.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "soak_checks.hpp"
#include "visatec/engine/progress_bar.hpp"
#include "visatec/engine/sanitizers.hpp"

namespace fs = std::filesystem;
using namespace visatec::soak;
using Clock = std::chrono::steady_clock;

namespace {

// Under AddressSanitizer robotd's RSS is no measure of a leak: its fake stacks
// (detect_stack_use_after_return, the asan preset) are touched frame by frame
// and add about 5 MB over the first seconds of a short soak, then stay flat.
// LeakSanitizer checks robotd at its SIGTERM exit instead, and a leak is a
// non-zero exit, a failed check.
// Under ThreadSanitizer neither: its shadow memory and clocks grow with every
// page and lock robotd touches (3.4 MB in the 30 s of the short soak, tsan preset);
// the asan preset checks leaks.
#if defined(VISATEC_ADDRESS_SANITIZER)
constexpr bool kRssShowsLeaks = false;
constexpr const char* kRssNotChecked = " (ASan: not checked, LeakSanitizer is)";
#elif defined(VISATEC_THREAD_SANITIZER)
constexpr bool kRssShowsLeaks = false;
constexpr const char* kRssNotChecked = " (TSan: not checked, the asan build is)";
#else
constexpr bool kRssShowsLeaks = true;
constexpr const char* kRssNotChecked = "";
#endif

struct Options {
  fs::path visatec;
  fs::path pipeline;
  fs::path output = "build/soak";
  std::vector<std::string> links{"tcp", "pty"};
  int iterations = 500;      // servo iterations per link
  int run_iterations = 60;   // at most per run
  std::uint64_t seed = 1;
  double fault_probability = 0.03;
  std::vector<std::string> faults{"drop", "split", "garbage", "slow", "miss-heartbeat"};
  double slow_reply = 0.3;         // below the reply timeout: transparent
  // A missed heartbeat is noticed only with a motion longer than the client's
  // heartbeat timeout; 0.2 s timed out without a fault on the loaded 2-core machine.
  double motion_time = 0.5;
  double heartbeat = 0.05;
  double heartbeat_timeout = 0.4;
  int width = 160, height = 120;
  double run_timeout = 0;  // 0: from the iterations and the client's timeouts
};

const std::array<double, 6> kStart{0.2, -0.15, 0.45, 3.14159265358979, 0, 0};

// A child process with stdout and stderr in files.
struct Child {
  pid_t pid = -1;
  int status = 0;
  rusage usage{};
  bool exited = false;
};

Child spawn(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
  Child child;
  child.pid = ::fork();
  if (child.pid == 0) {
    ::setpgid(0, 0);
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (child.pid < 0) throw std::runtime_error("cannot fork: " + std::string(std::strerror(errno)));
  return child;
}

bool poll_exit(Child& child) {
  if (child.exited) return true;
  if (::wait4(child.pid, &child.status, WNOHANG, &child.usage) == child.pid) child.exited = true;
  return child.exited;
}

void kill_and_reap(Child& child) {
  if (child.exited || child.pid <= 0) return;
  ::kill(-child.pid, SIGKILL);
  ::wait4(child.pid, &child.status, 0, &child.usage);
  child.exited = true;
}

struct Resources {
  long rss_kib = -1;
  int fds = -1;
};

Resources measure(pid_t pid) {
  Resources r;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) r.rss_kib = std::stol(line.substr(6));
  std::error_code ec;
  int count = 0;
  for (auto it = fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec); !ec && it != fs::directory_iterator();
       it.increment(ec))
    ++count;
  if (!ec) r.fds = count;
  return r;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int count_lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// The kind of a failed run's robot error, from `visatec: error:`'s message.
std::string error_kind(const std::string& message) {
  if (message.find("no heartbeat") != std::string::npos) return "timeout (heartbeat)";
  if (message.find("garbled") != std::string::npos) return "protocol (garbled)";
  if (message.find("closed the link") != std::string::npos || message.find("link lost") != std::string::npos)
    return "link lost";
  if (message.find("no acknowledgement") != std::string::npos || message.find("timed out") != std::string::npos ||
      message.find("timeout") != std::string::npos || message.find("no reply") != std::string::npos)
    return "timeout (reply)";
  return "other";
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

std::string numbers(const double* v, int n) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

bool near(const PoseArray& a, const PoseArray& b) {
  for (int k = 0; k < 6; ++k)
    if (std::abs(a[std::size_t(k)] - b[std::size_t(k)]) > 1e-7) return false;
  return true;
}

struct LinkReport {
  std::string link;
  int iterations = 0, runs = 0, completed = 0, completed_with_faults = 0, failed = 0;
  std::map<std::string, int> errors;   // clear errors by kind
  std::map<std::string, int> injected;  // by robotd, by kind
  int executed = 0;
  double longest_run_s = 0;
  std::vector<std::string> problems;  // each a failed check
  Resources robotd_start, robotd_end;
  Resources client_early, client_end;  // of the longest run that completed
  int client_rows_measured = 0;
  long client_max_rss_first = 0, client_max_rss_last = 0;
  double seconds = 0;
};

std::map<std::string, int> injected_faults(const fs::path& robotd_log) {
  std::map<std::string, int> kinds;
  std::ifstream in(robotd_log);
  // robotd's log line of each drawn fault: "controller: fault injection: KIND on VERB ID".
  const std::string marker = "controller: fault injection: ";
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(marker);
    if (at == std::string::npos) continue;
    std::istringstream s(line.substr(at + marker.size()));
    std::string kind, on;
    if (s >> kind >> on && on == "on") ++kinds[kind];
  }
  return kinds;
}

int total(const std::map<std::string, int>& counts) {
  int sum = 0;
  for (const auto& [kind, count] : counts) sum += count;
  return sum;
}

LinkReport soak_link(const Options& o, const std::string& link, std::uint64_t seed) {
  LinkReport report;
  report.link = link;
  const auto begin = Clock::now();
  const fs::path dir = o.output / link;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Limits limits;

  std::vector<std::string> robotd{o.visatec.string(), "robotd", "--start", numbers(kStart.data(), 6),
                                  "--workspace-min", numbers(limits.workspace_min.data(), 3), "--workspace-max",
                                  numbers(limits.workspace_max.data(), 3), "--max-step-translation",
                                  std::to_string(limits.max_step_translation), "--max-step-rotation",
                                  std::to_string(limits.max_step_rotation), "--motion-time",
                                  std::to_string(o.motion_time), "--heartbeat", std::to_string(o.heartbeat),
                                  "--slow-reply", std::to_string(o.slow_reply), "--fault-probability",
                                  std::to_string(o.fault_probability), "--fault-seed", std::to_string(seed)};
  if (link == "pty") robotd.push_back("--pty");
  for (const auto& f : o.faults) robotd.insert(robotd.end(), {"--fault", f});
  const fs::path robotd_out = dir / "robotd.out", robotd_log = dir / "robotd.log";
  Child controller = spawn(robotd, robotd_out, robotd_log);
  std::string listening;
  for (int i = 0; i < 500 && listening.empty(); ++i) {
    std::ifstream in(robotd_out);
    std::getline(in, listening);
    if (poll_exit(controller)) break;
    if (listening.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (listening.rfind("robotd listening ", 0) != 0) {
    kill_and_reap(controller);
    report.problems.push_back("robotd did not start: " + read_text(robotd_log));
    return report;
  }
  const std::string address = listening.substr(listening.rfind(' ') + 1);
  const std::string backend = link == "pty" ? "serial" : "tcp";
  report.robotd_start = measure(controller.pid);

  visatec::ProgressBar bar("soak " + link);
  std::vector<PoseArray> motions_before;  // robotd's executed log before this run
  PoseArray pose_before = kStart;
  int next_log = 50;
  double longest_completed = -1;
  for (int run = 0; report.iterations < o.iterations; ++run) {
    const int left = o.iterations - report.iterations;
    const int max_ticks = std::min(o.run_iterations, left);
    const fs::path run_dir = dir / ("run_" + std::to_string(run));
    const std::vector<std::string> client{
        o.visatec.string(), "run", o.pipeline.string(), "--set", "backend=" + backend, "--set",
        "connection=" + address, "--set", "seed=" + std::to_string(seed * 1000 + std::uint64_t(run)), "--set",
        "output=" + run_dir.string(), "--set", "tolerance=0", "--set", "supervisor.stop_when_centered=false",
        "--set", "supervisor.max_iterations=" + std::to_string(max_ticks), "--set",
        "camera.width=" + std::to_string(o.width), "--set", "camera.height=" + std::to_string(o.height), "--set",
        "camera.antialias=0", "--set", "robot.heartbeat_timeout=" + std::to_string(o.heartbeat_timeout)};
    fs::create_directories(run_dir);
    // A hang detector, generous for a loaded machine: per iteration the
    // client's worst robot call (connect 1 s + reply 1 s + motion) and a
    // render; per run the program's start and close (POV-Ray, the gnuplot
    // plot), which took 50 s under load 10 on two cores.
    const double bound =
        o.run_timeout > 0 ? o.run_timeout : 90 + max_ticks * (8.0 + o.motion_time + o.slow_reply);
    const int faults_before = total(injected_faults(robotd_log));
    const auto run_begin = Clock::now();
    Child c = spawn(client, run_dir / "stdout.txt", run_dir / "stderr.txt");
    Resources early, last;
    int early_rows = 0;
    bool hung = false;
    while (!poll_exit(c)) {
      const Resources now = measure(c.pid);
      if (now.rss_kib > 0) last = now;
      if (early.rss_kib < 0) {
        // Past the warm-up (the first renders, the thread pools).
        const int rows = count_lines(run_dir / "servo.csv") - 1;
        if (rows >= std::min(10, max_ticks / 3) && now.rss_kib > 0) {
          early = now;
          early_rows = rows;
        }
      }
      if (std::chrono::duration<double>(Clock::now() - run_begin).count() > bound) {
        hung = true;
        kill_and_reap(c);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - run_begin).count();
    report.longest_run_s = std::max(report.longest_run_s, seconds);
    ++report.runs;
    const std::string where = link + " run " + std::to_string(run) + ": ";
    const std::string errors = read_text(run_dir / "stderr.txt");

    // The executed motions of this run: robotd's log grows by them.
    const std::vector<PoseArray> motions = read_executed(robotd_out);
    const std::vector<PoseArray> run_motions(motions.begin() + std::ptrdiff_t(motions_before.size()), motions.end());
    const CsvCheck csv = check_csv(run_dir / "servo.csv");
    report.iterations += csv.rows;
    if (!csv.problem.empty()) report.problems.push_back(where + csv.problem);
    // Every row's tool pose is one the controller reached (the CSV is the truth so far).
    for (std::size_t i = 0; i < csv.tools.size(); ++i) {
      bool reached = near(csv.tools[i], pose_before);
      for (const auto& m : run_motions) reached = reached || near(csv.tools[i], m);
      if (!reached) report.problems.push_back(where + "CSV row " + std::to_string(i + 1) + ": a pose robotd never reached");
    }
    // One command per iteration: motions beyond the rows' count plus the one in flight would be lost rows.
    if (int(run_motions.size()) > csv.rows + 1)
      report.problems.push_back(where + std::to_string(run_motions.size()) + " motions executed but " +
                                std::to_string(csv.rows) + " CSV rows");
    motions_before = motions;
    if (!motions.empty()) pose_before = motions.back();

    if (hung) {
      report.problems.push_back(where + "still running after " + std::to_string(bound) + " s (a hang)");
    } else if (WIFSIGNALED(c.status)) {
      report.problems.push_back(where + "killed by signal " + std::to_string(WTERMSIG(c.status)) + "\n" + errors);
    } else if (WEXITSTATUS(c.status) == 0) {
      ++report.completed;
      if (total(injected_faults(robotd_log)) > faults_before) ++report.completed_with_faults;
      if (csv.rows != max_ticks)
        report.problems.push_back(where + "ended well after " + std::to_string(csv.rows) + " of " +
                                  std::to_string(max_ticks) + " iterations");
      if (seconds > longest_completed && early.rss_kib > 0) {
        longest_completed = seconds;
        report.client_early = early;
        report.client_end = last;
        report.client_rows_measured = early_rows;
      }
    } else {
      ++report.failed;
      // One clear error naming the robot node and the link.
      const auto at = errors.find("visatec: error: ");
      const std::string message = at == std::string::npos ? "" : errors.substr(at, errors.find('\n', at) - at);
      const bool names_link = message.find(address) != std::string::npos;
      const bool names_node = message.find("robot") != std::string::npos;
      if (WEXITSTATUS(c.status) != 1 || message.empty() || !names_link || !names_node)
        report.problems.push_back(where + "exit " + std::to_string(WEXITSTATUS(c.status)) +
                                  " without one clear robot error naming " + address + ":\n" + errors);
      else
        ++report.errors[error_kind(message)];
    }
    const long max_rss = c.usage.ru_maxrss;
    if (run == 0) report.client_max_rss_first = max_rss;
    report.client_max_rss_last = max_rss;
    bar.update(std::size_t(std::min(report.iterations, o.iterations)), std::size_t(o.iterations));
    if (!bar.enabled() && report.iterations >= next_log) {
      std::fprintf(stderr, "soak %s: %d/%d iterations, %d runs (%d ended in a clear error), %zu problems\n",
                   link.c_str(), report.iterations, o.iterations, report.runs, report.failed, report.problems.size());
      while (next_log <= report.iterations) next_log += 50;
    }
    if (!poll_exit(controller)) continue;
    report.problems.push_back(link + ": robotd exited during the soak: " + read_text(robotd_log));
    break;
  }
  bar.finish();
  const auto motions = read_executed(robotd_out);
  report.executed = int(motions.size());
  for (auto& p : check_motions(kStart, motions, limits)) report.problems.push_back(link + ": " + p);
  if (!poll_exit(controller)) {
    report.robotd_end = measure(controller.pid);
    ::kill(controller.pid, SIGTERM);
    for (int i = 0; i < 300 && !poll_exit(controller); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!poll_exit(controller)) report.problems.push_back(link + ": robotd did not stop on SIGTERM");
    kill_and_reap(controller);
    if (WIFEXITED(controller.status) && WEXITSTATUS(controller.status) != 0)
      report.problems.push_back(link + ": robotd exited " + std::to_string(WEXITSTATUS(controller.status)) + ":\n" +
                                read_text(robotd_log));
  }
  report.injected = injected_faults(robotd_log);
  // Flat: a few pages of slack for allocator noise, no open file more.
  if (report.robotd_end.fds > report.robotd_start.fds)
    report.problems.push_back(link + ": robotd's open files grew from " + std::to_string(report.robotd_start.fds) +
                              " to " + std::to_string(report.robotd_end.fds));
  if (kRssShowsLeaks && report.robotd_end.rss_kib > report.robotd_start.rss_kib + 2048)
    report.problems.push_back(link + ": robotd's memory grew from " + std::to_string(report.robotd_start.rss_kib) +
                              " to " + std::to_string(report.robotd_end.rss_kib) + " KiB");
  if (report.client_early.fds > 0 && report.client_end.fds > report.client_early.fds)
    report.problems.push_back(link + ": the client's open files grew within a run from " +
                              std::to_string(report.client_early.fds) + " to " + std::to_string(report.client_end.fds));
  report.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return report;
}

std::string counts(const std::map<std::string, int>& m) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : m) parts.push_back(k + " " + std::to_string(v));
  return parts.empty() ? "none" : join(parts, ", ");
}

std::string table(const Options& o, const std::vector<LinkReport>& reports) {
  std::ostringstream s;
  s << "Seed " << o.seed << ", fault probability " << o.fault_probability << " per request (" << join(o.faults, ", ")
    << "), motion " << o.motion_time << " s, heartbeat timeout " << o.heartbeat_timeout << " s, slow replies "
    << o.slow_reply << " s, " << o.width << "x" << o.height << " renders, at most " << o.run_iterations
    << " iterations a run.\n\n";
  s << "| | " << join([&] {
    std::vector<std::string> v;
    for (const auto& r : reports) v.push_back(r.link);
    return v;
  }(), " | ") << " |\n|---|";
  for (std::size_t i = 0; i < reports.size(); ++i) s << "---|";
  s << "\n";
  const auto row = [&](const std::string& name, auto value) {
    s << "| " << name << " |";
    for (const auto& r : reports) s << " " << value(r) << " |";
    s << "\n";
  };
  row("servo iterations (CSV rows)", [](const LinkReport& r) { return std::to_string(r.iterations); });
  row("runs: completed (of them with faults recovered) / clear error", [](const LinkReport& r) {
    return std::to_string(r.completed) + " (" + std::to_string(r.completed_with_faults) + ") / " +
           std::to_string(r.failed);
  });
  row("faults injected", [](const LinkReport& r) { return counts(r.injected); });
  row("clear errors", [](const LinkReport& r) { return counts(r.errors); });
  row("executed motions, outside the limits", [](const LinkReport& r) { return std::to_string(r.executed) + ", 0"; });
  row("robotd RSS start -> end (KiB)", [](const LinkReport& r) {
    return std::to_string(r.robotd_start.rss_kib) + " -> " + std::to_string(r.robotd_end.rss_kib) +
           (kRssShowsLeaks ? "" : kRssNotChecked);
  });
  row("robotd open files start -> end", [](const LinkReport& r) {
    return std::to_string(r.robotd_start.fds) + " -> " + std::to_string(r.robotd_end.fds);
  });
  row("client RSS after warm-up -> end of its longest run (KiB)", [](const LinkReport& r) {
    return std::to_string(r.client_early.rss_kib) + " -> " + std::to_string(r.client_end.rss_kib);
  });
  row("client open files after warm-up -> end", [](const LinkReport& r) {
    return std::to_string(r.client_early.fds) + " -> " + std::to_string(r.client_end.fds);
  });
  row("client peak RSS first -> last run (KiB)", [](const LinkReport& r) {
    return std::to_string(r.client_max_rss_first) + " -> " + std::to_string(r.client_max_rss_last);
  });
  row("longest run (s)", [](const LinkReport& r) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", r.longest_run_s);
    return std::string(b);
  });
  row("soak time (s)", [](const LinkReport& r) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", r.seconds);
    return std::string(b);
  });
  row("failed checks", [](const LinkReport& r) { return std::to_string(r.problems.size()); });
  return s.str();
}

fs::path this_program_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.visatec = this_program_dir() / "visatec";
  o.pipeline = fs::path(VISATEC_SOURCE_DIR) / "pipelines/servo_center.yaml";
  CLI::App app{"visatec-robot-soak: servo_center.yaml against visatec robotd over TCP and a pty with random faults"};
  app.add_option("-o,--output", o.output, "output folder (runs, robotd logs, soak.md)")->capture_default_str();
  app.add_option("--iterations", o.iterations, "servo iterations per link")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--run-iterations", o.run_iterations, "servo iterations a run at most")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--link", o.links, "tcp, pty (repeatable)")->check(CLI::IsMember({"tcp", "pty"}));
  app.add_option("--seed", o.seed, "seed of the faults and the searches")->capture_default_str();
  app.add_option("--fault-probability", o.fault_probability, "per request")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app.add_option("--fault", o.faults, "fault kinds (repeatable)")
      ->check(CLI::IsMember({"drop", "split", "garbage", "slow", "miss-heartbeat"}));
  app.add_option("--slow-reply", o.slow_reply, "seconds a slow reply waits")->capture_default_str();
  app.add_option("--motion-time", o.motion_time, "seconds a motion takes")->capture_default_str();
  app.add_option("--heartbeat-timeout", o.heartbeat_timeout, "the client's")->capture_default_str();
  app.add_option("--width", o.width, "render width")->capture_default_str();
  app.add_option("--height", o.height, "render height")->capture_default_str();
  app.add_option("--visatec", o.visatec, "the visatec program")->capture_default_str();
  app.add_option("--pipeline", o.pipeline, "the servo pipeline")->check(CLI::ExistingFile)->capture_default_str();
  app.add_option("--run-timeout", o.run_timeout, "seconds a run may take (0: from its iterations)");
  CLI11_PARSE(app, argc, argv);
  if (!fs::exists(o.visatec)) {
    std::cerr << "visatec-robot-soak: error: " << o.visatec << " does not exist (--visatec)\n";
    return 2;
  }
  std::vector<LinkReport> reports;
  for (std::size_t i = 0; i < o.links.size(); ++i) reports.push_back(soak_link(o, o.links[i], o.seed + i));
  const std::string summary = table(o, reports);
  std::ofstream(o.output / "soak.md") << summary;
  std::cout << summary;
  int problems = 0;
  for (const auto& r : reports)
    for (const auto& p : r.problems) {
      std::cerr << "visatec-robot-soak: failed check: " << p << "\n";
      ++problems;
    }
  return problems == 0 ? 0 : 1;
}
