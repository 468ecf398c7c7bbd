#pragma once
// `visatec robotd` in a child process for end-to-end tests: on a free loopback
// port, with the controller limits the shipped pipelines' robot nodes use;
// stopped (SIGTERM) with the object, or earlier by stop().
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include <catch2/catch.hpp>

namespace visatec::test {

// `visatec robotd` on a free loopback port; stops with the object.
class Robotd {
 public:
  explicit Robotd(const std::string& start) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      // The controller's own limits, as the pipeline's robot node has them.
      ::execl(VISATEC_CLI, VISATEC_CLI, "robotd", "--port", "0", "--quiet", "--start", start.c_str(),
              "--max-step-translation", "0.7", "--workspace-min", "-0.4,-0.4,0.2", "--workspace-max", "0.4,0.4,0.8",
              nullptr);
      ::_exit(127);
    }
    ::close(fds[1]);
    std::string line;
    char c;
    while (::read(fds[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(fds[0]);
    const auto colon = line.rfind(':');
    REQUIRE(line.rfind("robotd listening tcp", 0) == 0);
    port_ = line.substr(colon + 1);
  }
  ~Robotd() { stop(); }
  // The controller goes away, as a robot link that drops.
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::string connection() const { return "127.0.0.1:" + port_; }

 private:
  pid_t pid_ = -1;
  std::string port_;
};

}  // namespace visatec::test
