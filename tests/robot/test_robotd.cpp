// The `visatec robotd` executable: started as a child process, driven over TCP
// and over its pty, stopped with SIGTERM. Its stdout lists every executed
// motion, which the tests check against the limits robotd was given.
#include <catch2/catch.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <thread>

#include "robot_test_support.hpp"

using namespace visatec;
using namespace visatec::robot;
using namespace visatec::robot::testing;

namespace {

const char* const kVisatec = VISATEC_BINARY_DIR "/bin/visatec";

// A child process with its stdout on a pipe; SIGTERM and reaped on destruction.
class Robotd {
 public:
  explicit Robotd(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), {kVisatec, "robotd"});
    int pipe_fds[2];
    REQUIRE(::pipe(pipe_fds) == 0);
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      ::dup2(pipe_fds[1], STDOUT_FILENO);
      ::close(pipe_fds[0]);
      ::close(pipe_fds[1]);
      std::vector<char*> argv;
      for (auto& a : arguments) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(kVisatec, argv.data());
      ::_exit(127);
    }
    ::close(pipe_fds[1]);
    out_ = LineChannel(UniqueFd(pipe_fds[0]), "robotd stdout");
  }
  ~Robotd() { finish(); }

  std::optional<std::string> line(double seconds = 2.0) {
    try {
      return out_.read_line(deadline_after(seconds));
    } catch (const RobotError&) {
      return std::nullopt;  // the child exited
    }
  }

  // SIGTERM, then every remaining stdout line and the exit status.
  int finish(std::vector<std::string>* rest = nullptr) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    while (auto l = line(2.0))
      if (rest) rest->push_back(*l);
    int status = 0;
    for (int i = 0; i < 200 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (::waitpid(pid_, &status, WNOHANG) == 0) {  // still alive: never leave it behind
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    pid_ = -1;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  LineChannel out_;
};

std::vector<std::string> limit_arguments() {
  return {"--start", "0,0,0.45,0,0,0", "--workspace-min", "-0.5,-0.5,0.1", "--workspace-max", "0.5,0.5,0.8",
          "--max-step-translation", "0.1", "--max-step-rotation", "0.3", "--heartbeat", "0.05"};
}

// "executed SEQ x y z rx ry rz" lines: each pose inside robotd's limits, each a
// step within the limits from the one before.
int require_executed_within_limits(const std::vector<std::string>& lines) {
  Pose previous = test_start();
  int count = 0;
  for (const auto& line : lines) {
    if (line.rfind("executed ", 0) != 0) continue;
    std::istringstream in(line.substr(9));
    long long sequence = 0;
    std::array<double, 6> v{};
    in >> sequence >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
    REQUIRE(in);
    REQUIRE(sequence == ++count);
    const Pose pose = Pose::from_array(v);
    INFO(line);
    REQUIRE(test_limits().check_motion(previous, pose).empty());
    previous = pose;
  }
  return count;
}

SafetyLimits loose_limits() {
  SafetyLimits loose;
  loose.workspace_min = {-10, -10, -10};
  loose.workspace_max = {10, 10, 10};
  loose.max_step_translation = 5;
  loose.max_step_rotation = 3;
  return loose;
}

}  // namespace

TEST_CASE("visatec robotd: serves tcp on a free loopback port and enforces its limits", "[robot][robotd]") {
  if (!std::filesystem::exists(kVisatec)) {
    WARN("build the visatec target to run this test: " << kVisatec);
    return;
  }
  auto arguments = limit_arguments();
  arguments.insert(arguments.end(), {"--port", "0"});
  Robotd robotd(arguments);
  const auto first = robotd.line();
  REQUIRE(first.has_value());
  REQUIRE(first->rfind("robotd listening tcp 127.0.0.1:", 0) == 0);
  const std::string connection = first->substr(std::string("robotd listening tcp ").size());

  LineProtocolRobot robot(make_tcp_transport(connection), loose_limits(), fast_timeouts());
  REQUIRE(robot.move_by(step_x(0.05)).sequence == 1);
  REQUIRE(robot.move_by(Pose::from_array({0, 0.05, 0, 0, 0, 0.2})).sequence == 2);
  // Only robotd's own limits stand in the way of these.
  REQUIRE(require_robot_error([&] { robot.move_by(step_x(0.3)); }).code() == ErrorCode::Rejected);
  REQUIRE(require_robot_error([&] { robot.move_to(Pose::from_array({0, 0, 0.9, 0, 0, 0})); }).code() ==
          ErrorCode::Rejected);
  const RobotState state = robot.state();
  REQUIRE(state.sequence == 2);

  std::vector<std::string> rest;
  REQUIRE(robotd.finish(&rest) == 0);
  REQUIRE(require_executed_within_limits(rest) == 2);
}

TEST_CASE("visatec robotd: serves a pty and recovers from an injected link drop", "[robot][robotd][faults]") {
  if (!std::filesystem::exists(kVisatec)) {
    WARN("build the visatec target to run this test: " << kVisatec);
    return;
  }
  auto arguments = limit_arguments();
  arguments.insert(arguments.end(), {"--pty", "--fault", "drop", "--fault-after", "3"});
  Robotd robotd(arguments);
  const auto first = robotd.line();
  REQUIRE(first.has_value());
  REQUIRE(first->rfind("robotd listening pty /dev/", 0) == 0);
  const std::string device = first->substr(std::string("robotd listening pty ").size());

  LineProtocolRobot robot(make_serial_transport(device), test_limits(), fast_timeouts());
  REQUIRE(robot.move_by(step_x(0.02)).sequence == 1);  // HELLO, STATE, MOVE_BY
  const RobotError e = require_robot_error([&] { robot.move_by(step_x(0.02)); });
  REQUIRE(e.code() == ErrorCode::Timeout);
  REQUIRE(robot.move_by(step_x(0.02)).sequence == 2);  // a new session; the dropped motion never ran
  REQUIRE(robot.sessions_opened() == 2);

  std::vector<std::string> rest;
  REQUIRE(robotd.finish(&rest) == 0);
  REQUIRE(require_executed_within_limits(rest) == 2);
}

TEST_CASE("visatec robotd: bad limits are a usage error with exit status 2", "[robot][robotd]") {
  if (!std::filesystem::exists(kVisatec)) {
    WARN("build the visatec target to run this test: " << kVisatec);
    return;
  }
  Robotd robotd({"--start", "0,0,5,0,0,0"});
  REQUIRE_FALSE(robotd.line(2.0).has_value());  // prints no address
  REQUIRE(robotd.finish() == 2);
}
