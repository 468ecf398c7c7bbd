// Fuzz target: the robot line protocol (robot/PROTOCOL.md) on both sides. The
// first byte picks the side:
//   0 mod 3: protocol::decode of each line, then the field readers on what it
//            gives; a decoded message must encode and decode to itself.
//   1 mod 3: the client (LineProtocolRobot) reading replies. The rest of the
//            input is what the controller sends, one session per chunk (chunks
//            are separated by a 0xFF byte; every link failure opens the next
//            session), while the client connects, reads the state, moves to,
//            moves by, pings and stops. Every failure must be a RobotError
//            naming the link.
//   2 mod 3: the controller (SimulatedController over TCP on loopback) reading
//            requests: the rest of the input is what a client sends; every line
//            the controller answers must be a well-formed message, and it must
//            close the link once the client has.
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "visatec/robot/line_protocol_robot.hpp"
#include "visatec/robot/simulated_controller.hpp"

namespace {

using namespace visatec;
using namespace visatec::robot;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::abort();
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(separator, begin);
    out.push_back(text.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
    if (end == std::string_view::npos) return out;
    begin = end + 1;
  }
}

// ---- decode -------------------------------------------------------------------

void fuzz_decode(std::string_view input) {
  for (std::string_view line : split(input, '\n')) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    protocol::Message message;
    try {
      message = protocol::decode(line);
    } catch (const RobotError& e) {
      if (e.code() != ErrorCode::Protocol) finding(std::string("decode threw a non-protocol error: ") + e.what());
      continue;
    }
    std::string encoded;
    try {
      encoded = protocol::encode(message);
    } catch (const RobotError& e) {
      finding(std::string("a decoded message does not encode: ") + e.what());
    }
    if (protocol::decode(std::string_view(encoded).substr(0, encoded.size() - 1)) != message)
      finding("a decoded message does not encode to itself: " + encoded);
    for (const std::string& field : message.fields) {
      try {
        protocol::parse_number(field);
      } catch (const RobotError&) {
      }
      try {
        protocol::parse_integer(field);
      } catch (const RobotError&) {
      }
      protocol::error_from_name(field);
    }
    for (std::size_t offset = 0; offset <= message.fields.size(); ++offset) {
      try {
        protocol::parse_pose(message, offset);
      } catch (const RobotError&) {
      }
      protocol::join_text(message, offset);
    }
  }
}

// ---- client -------------------------------------------------------------------

const std::string kLink = "fuzz link";

// Each open() is a new session whose controller sends the next chunk and then
// stops sending (its side is shut for writing, so reads see the end at once;
// what the client writes is kept unread).
class ScriptedTransport : public Transport {
 public:
  explicit ScriptedTransport(std::vector<std::string_view> chunks) : chunks_(std::move(chunks)) {}
  UniqueFd open(Clock::time_point) override {
    if (next_ >= chunks_.size()) throw RobotError(ErrorCode::LinkLost, kLink + ": no more sessions");
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) finding("socketpair failed");
    const std::string_view chunk = chunks_[next_++];
    std::size_t written = 0;
    while (written < chunk.size()) {
      const ssize_t n = ::write(fds[1], chunk.data() + written, chunk.size() - written);
      if (n <= 0) finding("cannot write a session's bytes");
      written += std::size_t(n);
    }
    ::shutdown(fds[1], SHUT_WR);
    controllers_.emplace_back(fds[1]);
    return UniqueFd(fds[0]);
  }
  std::string describe() const override { return kLink; }

 private:
  std::vector<std::string_view> chunks_;
  std::size_t next_ = 0;
  std::vector<UniqueFd> controllers_;
};

void fuzz_client(std::string_view input) {
  RobotTimeouts timeouts;  // nothing waits: every session's bytes are there at once
  timeouts.connect_s = timeouts.reply_s = timeouts.heartbeat_s = timeouts.motion_s = 0.5;
  LineProtocolRobot robot(std::make_unique<ScriptedTransport>(split(input, '\xff')), SafetyLimits{}, timeouts);
  const Pose home = Pose::from_array({0.1, 0.2, 0.5, 3.1, 0, 0});
  const Pose step = Pose::from_array({0.01, 0, 0, 0, 0, 0.05});
  const auto attempt = [&](auto call) {
    try {
      call();
    } catch (const RobotError& e) {
      visatec::fuzz::require_names(e, kLink);
    }
  };
  attempt([&] { robot.connect(); });
  attempt([&] { robot.state(); });
  attempt([&] { robot.move_to(home); });
  attempt([&] { robot.move_by(step); });
  attempt([&] { robot.ping(); });
  attempt([&] { robot.stop(); });
}

// ---- controller ---------------------------------------------------------------

struct Controller {
  std::unique_ptr<SimulatedController> controller;
  int port = 0;
};

Controller& controller() {
  static Controller* c = [] {
    auto* out = new Controller;
    ControllerOptions options;
    options.start = Pose::from_array({0.1, 0.2, 0.5, 3.1, 0, 0});
    out->controller = std::make_unique<SimulatedController>(options);
    out->port = out->controller->listen_tcp();
    out->controller->start();
    return out;
  }();
  return *c;
}

// The controller answers every garbled line with an ERR of its own (a poll and
// a send each): 8000 empty lines take 1.5 s under the sanitizers, linear work
// rather than a hang, so the controller reads the first 4 KiB (eight of its
// longest lines) and -timeout=1 stays a test for hangs.
constexpr std::size_t kControllerInput = 4096;

void fuzz_controller(std::string_view input) {
  input = input.substr(0, kControllerInput);
  UniqueFd fd;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(std::uint16_t(controller().port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // libFuzzer's timer for -timeout (SIGALRM every second, no SA_RESTART)
  // interrupts a blocking connect now and then: EINTR, found after 100 000
  // executions; EADDRNOTAVAIL would be this side's loopback ports all in
  // TIME_WAIT. Neither is the controller refusing, so both are tried again.
  for (int attempt = 0;; ++attempt) {
    fd = UniqueFd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (::connect(fd.get(), reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) break;
    if ((errno != EINTR && errno != EADDRNOTAVAIL) || attempt == 50)
      finding(std::string("cannot connect: ") + std::strerror(errno));
    ::usleep(10000);
  }
  // The client wakes only for 64 KiB of replies or the end of the link, not
  // for every reply: two hand-overs between the threads for most inputs, not
  // two a line, which on a loaded machine would make any long input slow.
  const int low_water = 65536;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_RCVLOWAT, &low_water, sizeof low_water);
  std::string replies;
  std::size_t written = 0;
  bool shut = false;
  for (;;) {
    if (!shut && written == input.size()) {
      ::shutdown(fd.get(), SHUT_WR);
      shut = true;
    }
    pollfd p{fd.get(), short(POLLIN | POLLRDHUP | (shut ? 0 : POLLOUT)), 0};
    if (::poll(&p, 1, 2000) == 0) finding("the controller did not close the link after the client had");
    if (p.revents & POLLOUT) {
      const ssize_t n = ::send(fd.get(), input.data() + written, input.size() - written, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) written += std::size_t(n);
    }
    if (p.revents & (POLLIN | POLLRDHUP | POLLHUP | POLLERR)) {
      bool closed = false;
      for (;;) {
        char buffer[65536];
        const ssize_t n = ::recv(fd.get(), buffer, sizeof buffer, MSG_DONTWAIT);
        if (n > 0) {
          replies.append(buffer, std::size_t(n));
          continue;
        }
        closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
        break;
      }
      if (closed) break;  // the controller closed the link
    }
  }
  // A last line without its LF is one the controller gave up writing (its
  // write deadline passed while the replies waited to be read).
  if (const auto last = replies.rfind('\n'); last != replies.size() - 1) replies.resize(last == std::string::npos ? 0 : last + 1);
  for (std::string_view line : split(replies, '\n')) {
    if (line.empty()) continue;
    try {
      protocol::decode(line);
    } catch (const RobotError& e) {
      finding(std::string("the controller sent a malformed line: ") + e.what());
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)quiet;
  if (size == 0) return 0;
  const std::string_view input(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0: fuzz_decode(input); break;
    case 1: fuzz_client(input); break;
    default: fuzz_controller(input); break;
  }
  return 0;
}
