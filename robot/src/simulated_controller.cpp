#include "visatec/robot/simulated_controller.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace visatec::robot {

using protocol::Message;

struct SimulatedController::Motion {
  std::uint64_t id = 0;
  Pose target;
  Clock::time_point end;
  Clock::time_point next_beat;
};

namespace {
Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

SimulatedController::SimulatedController(ControllerOptions options)
    : options_(std::move(options)),
      faults_(options_.faults),
      fault_random_(options_.faults.seed),
      robot_(options_.start, options_.limits) {
  if (!(options_.heartbeat_interval_s > 0))
    throw RobotError(ErrorCode::Config, "controller: heartbeat interval must be positive");
  if (!(options_.faults.probability >= 0 && options_.faults.probability <= 1))
    throw RobotError(ErrorCode::Config, "controller: fault probability must lie in 0..1");
}

SimulatedController::~SimulatedController() { stop(); }

int SimulatedController::listen_tcp(const std::string& host, int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const std::string ip = host == "localhost" ? "127.0.0.1" : host;
  if (port < 0 || port > 65535 || ::inet_pton(AF_INET, ip.c_str(), &address.sin_addr) != 1)
    throw RobotError(ErrorCode::Config, "controller: cannot listen on \"" + host + ":" + std::to_string(port) +
                                            "\": need an IPv4 address and a port 0..65535");
  UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  const int one = 1;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (!fd.valid() || ::bind(fd.get(), reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(fd.get(), 4) != 0)
    throw RobotError(ErrorCode::LinkLost, "controller: cannot listen on " + ip + ":" + std::to_string(port) + ": " +
                                              std::strerror(errno));
  socklen_t length = sizeof address;
  ::getsockname(fd.get(), reinterpret_cast<sockaddr*>(&address), &length);
  listen_fd_ = std::move(fd);
  return ntohs(address.sin_port);
}

std::string SimulatedController::open_pty() {
  UniqueFd master(::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!master.valid() || ::grantpt(master.get()) != 0 || ::unlockpt(master.get()) != 0)
    throw RobotError(ErrorCode::LinkLost, std::string("controller: cannot open a pseudo-terminal: ") + std::strerror(errno));
  char path[256];
  if (::ptsname_r(master.get(), path, sizeof path) != 0)
    throw RobotError(ErrorCode::LinkLost, std::string("controller: ptsname failed: ") + std::strerror(errno));
  // Hold the slave open ourselves: without it the master reads EIO and polls
  // HUP whenever no client has the device open.
  UniqueFd slave(::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!slave.valid()) throw RobotError(ErrorCode::LinkLost, std::string("controller: cannot open ") + path);
  termios settings{};
  ::tcgetattr(slave.get(), &settings);
  ::cfmakeraw(&settings);  // no echo or line editing even before a client sets its mode
  ::tcsetattr(slave.get(), TCSANOW, &settings);
  pty_path_ = path;
  channel_ = LineChannel(std::move(master), "controller pty " + pty_path_);
  pty_slave_keepalive_ = std::move(slave);
  return pty_path_;
}

void SimulatedController::start() {
  stop_requested_ = false;
  thread_ = std::thread([this] {
    try {
      serve();
    } catch (const std::exception& e) {
      spdlog::error("controller stopped: {}", e.what());
    }
  });
}

void SimulatedController::stop() {
  stop_requested_ = true;
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

std::vector<ExecutedMotion> SimulatedController::executed_motions() const {
  std::lock_guard lock(mutex_);
  return robot_.executed_motions();
}

RobotState SimulatedController::state() const {
  std::lock_guard lock(mutex_);
  return state_locked();
}

RobotState SimulatedController::state_locked() const {
  RobotState state = robot_.state();
  state.moving = moving_.load();
  return state;
}

void SimulatedController::set_motion(std::unique_ptr<Motion> motion) {
  motion_ = std::move(motion);
  moving_ = motion_ != nullptr;  // state() reads this from other threads
}

bool SimulatedController::faults_armed() const {
  return session_ && session_messages_ > options_.faults.after_messages;
}

void SimulatedController::draw_faults(const Message& message) {
  const ControllerFaults& configured = options_.faults;
  if (configured.probability >= 1) return;  // faults_ stays the configured set
  faults_ = ControllerFaults{};
  faults_.after_messages = configured.after_messages;
  if (message.verb == "HELLO" || !faults_armed()) return;
  // Both numbers are drawn whether or not a fault comes, so a seed gives the
  // same faults to the same request sequence.
  const double chance = std::uniform_real_distribution<double>(0, 1)(fault_random_);
  const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, 1000)(fault_random_);
  std::vector<std::string> kinds;
  if (configured.drop_link) kinds.emplace_back("drop");
  if (configured.split_frames) kinds.emplace_back("split");
  if (configured.garbage) kinds.emplace_back("garbage");
  if (configured.slow_reply_s > 0) kinds.emplace_back("slow");
  if (configured.miss_heartbeat) kinds.emplace_back("miss-heartbeat");
  if (kinds.empty() || chance >= configured.probability) return;
  const std::string& kind = kinds[pick % kinds.size()];
  faults_.drop_link = kind == "drop";
  faults_.split_frames = kind == "split";
  faults_.garbage = kind == "garbage";
  faults_.slow_reply_s = kind == "slow" ? configured.slow_reply_s : 0;
  faults_.miss_heartbeat = kind == "miss-heartbeat";
  ++injected_;
  spdlog::info("controller: fault injection: {} on {} {}", kind, message.verb, message.id);
}

void SimulatedController::begin_session() {
  set_motion(nullptr);
  session_ = true;
  session_messages_ = 1;
  ++sessions_;
}

void SimulatedController::end_session(const char* why) {
  if (session_) spdlog::info("controller: session ended: {}", why);
  if (motion_) spdlog::info("controller: motion {} cancelled with the session", motion_->id);
  set_motion(nullptr);  // a robot halts when its link dies
  session_ = false;
  session_messages_ = 0;
  if (listen_fd_.valid()) channel_.close();  // TCP: the link is the connection
}

void SimulatedController::serve() {
  if (listen_fd_.valid()) return serve_tcp();
  if (channel_.is_open()) return serve_pty();
  throw RobotError(ErrorCode::Config, "controller: call listen_tcp() or open_pty() before serve()");
}

void SimulatedController::serve_tcp() {
  while (!stop_requested_) {
    pollfd fds[2] = {{listen_fd_.get(), POLLIN, 0}, {channel_.is_open() ? channel_.fd() : -1, POLLIN, 0}};
    ::poll(fds, 2, 5);
    const auto now = Clock::now();
    if (fds[0].revents & POLLIN) {
      UniqueFd client(::accept4(listen_fd_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
      if (client.valid()) {
        end_session("replaced by a new connection");
        const int one = 1;
        ::setsockopt(client.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        channel_ = LineChannel(std::move(client), "controller tcp link");
        last_received_ = now;
      }
    }
    if (!channel_.is_open()) continue;
    if (!handle_input(now) || !advance_motion(Clock::now())) end_session("link closed");
  }
  end_session("controller stopped");
}

void SimulatedController::serve_pty() {
  while (!stop_requested_) {
    pollfd fd{channel_.fd(), POLLIN, 0};
    ::poll(&fd, 1, 5);
    if (!handle_input(Clock::now()) || !advance_motion(Clock::now())) end_session("link closed");
  }
  end_session("controller stopped");
}

bool SimulatedController::handle_input(Clock::time_point now) {
  for (;;) {
    std::optional<std::string> line;
    try {
      line = channel_.read_line(now);
    } catch (const RobotError& e) {
      if (e.code() != ErrorCode::Protocol) return false;  // EOF or a read error
      ++garbled_;
      if (!reply_error(0, ErrorCode::Protocol, e.what())) return false;
      continue;
    }
    if (!line) break;
    if (deaf_until_hello_ && line->find("HELLO ") != 0) continue;  // the pulled cable hears nothing
    Message message;
    try {
      message = protocol::decode(*line);
    } catch (const RobotError& e) {
      ++garbled_;
      spdlog::warn("controller: {}", e.what());
      if (!reply_error(0, ErrorCode::Protocol, e.what())) return false;
      continue;
    }
    deaf_until_hello_ = false;
    last_received_ = now;
    if (session_) ++session_messages_;
    draw_faults(message);
    if (faults_armed() && faults_.drop_link && message.verb != "HELLO") {
      spdlog::info("controller: fault injection: dropping the link on {} {}", message.verb, message.id);
      end_session("fault injection: link dropped");
      if (!listen_fd_.valid()) deaf_until_hello_ = true;  // a pty cannot hang up: go silent instead
      return true;
    }
    first_reply_pending_ = true;
    if (!handle_message(message)) return false;
    if (!channel_.is_open()) return true;
  }
  // A client waiting for DONE sends nothing: the watchdog counts from the end
  // of the last motion, not during one.
  if (session_ && !motion_ && options_.watchdog_s > 0 && now - last_received_ > seconds(options_.watchdog_s)) {
    spdlog::info("controller: watchdog: no message for {} s", options_.watchdog_s);
    end_session("watchdog expired");
  }
  return true;
}

bool SimulatedController::handle_message(const Message& message) {
  const auto id = message.id;
  if (message.verb == "HELLO") {
    if (message.fields.size() < 2 || message.fields[0] != protocol::kMagic)
      return reply_error(id, ErrorCode::Version, "expected HELLO <id> VISATEC-ROBOT <version>");
    if (message.fields[1] != std::to_string(protocol::kVersion))
      return reply_error(id, ErrorCode::Version, "this controller speaks version " + std::to_string(protocol::kVersion));
    begin_session();
    const auto ms = [](double s) { return std::to_string(static_cast<long long>(s * 1000 + 0.5)); };
    return reply({"WELCOME", id, {protocol::kMagic, std::to_string(protocol::kVersion),
                                  ms(options_.heartbeat_interval_s), ms(options_.watchdog_s)}});
  }
  if (!session_) return reply_error(id, ErrorCode::LinkLost, "no session: send HELLO first");
  if (message.verb == "PING") {
    if (faults_armed() && faults_.miss_heartbeat) return true;
    return reply({"PONG", id, {}});
  }
  if (message.verb == "STATE") {
    std::vector<std::string> fields;
    {
      std::lock_guard lock(mutex_);
      const RobotState s = state_locked();
      fields = {std::to_string(s.sequence), s.moving ? "1" : "0"};
      protocol::append_pose(fields, s.wMt);
    }
    return reply({"STATE", id, std::move(fields)});
  }
  if (message.verb == "STOP") {
    if (motion_) {
      const auto cancelled = motion_->id;
      set_motion(nullptr);
      if (!reply_error(cancelled, ErrorCode::Stopped, "motion cancelled by STOP " + std::to_string(id))) return false;
    }
    std::vector<std::string> fields;
    {
      std::lock_guard lock(mutex_);
      fields = {std::to_string(robot_.sequence())};
      protocol::append_pose(fields, robot_.pose());
    }
    return reply({"STOPPED", id, std::move(fields)});
  }
  if (message.verb == "MOVE_TO" || message.verb == "MOVE_BY") {
    Pose argument;
    try {
      argument = protocol::parse_pose(message, 0);
    } catch (const RobotError& e) {
      return reply_error(id, ErrorCode::Protocol, e.what());
    }
    if (motion_) return reply_error(id, ErrorCode::Busy, "motion " + std::to_string(motion_->id) + " still running");
    Pose target;
    std::string why;
    {
      std::lock_guard lock(mutex_);
      target = message.verb == "MOVE_TO" ? argument : robot_.pose() * argument;
      why = robot_.check(target);
    }
    // The controller's own check, whatever the client checked.
    if (!why.empty()) {
      spdlog::warn("controller: rejected {} {}: {}", message.verb, id, why);
      return reply_error(id, ErrorCode::Rejected, "motion to " + target.to_string() + " rejected: " + why);
    }
    if (!reply({"ACK", id, {}})) return false;
    const auto now = Clock::now();
    set_motion(std::make_unique<Motion>(Motion{id, target, now + seconds(options_.motion_duration_s),
                                               now + seconds(options_.heartbeat_interval_s)}));
    return advance_motion(now);
  }
  return reply_error(id, ErrorCode::Protocol, "unknown request " + message.verb);
}

bool SimulatedController::advance_motion(Clock::time_point now) {
  if (!motion_) return true;
  if (now >= motion_->end) {
    const auto id = motion_->id;
    std::vector<std::string> fields;
    ExecutedMotion executed;
    {
      std::lock_guard lock(mutex_);
      robot_.move_to(motion_->target);  // checked again inside: never moves outside the limits
      set_motion(nullptr);
      last_received_ = now;  // the watchdog restarts when the client's wait ends
      executed = robot_.executed_motions().back();
      fields = {std::to_string(robot_.sequence())};
      protocol::append_pose(fields, robot_.pose());
    }
    if (options_.on_executed) options_.on_executed(executed);
    return reply({"DONE", id, std::move(fields)});
  }
  if (now >= motion_->next_beat) {
    motion_->next_beat = now + seconds(options_.heartbeat_interval_s);
    if (!(faults_armed() && faults_.miss_heartbeat)) return reply({"BEAT", motion_->id, {}});
  }
  return true;
}

bool SimulatedController::reply_error(std::uint64_t id, ErrorCode code, const std::string& text) {
  Message message{"ERR", id, {protocol::error_name(code)}};
  protocol::append_text(message.fields, text);
  return reply(message);
}

bool SimulatedController::reply(const Message& message) {
  const bool armed = faults_armed();
  // Slow and garbage faults hit the first reply to each request (its ACK, say),
  // so a request is delayed or corrupted once, not once per BEAT.
  const bool first_reply = std::exchange(first_reply_pending_, false);
  const auto& faults = faults_;
  try {
    if (armed && first_reply && faults.slow_reply_s > 0) {
      // Sleep in slices so stop() stays prompt.
      const auto until = Clock::now() + seconds(faults.slow_reply_s);
      while (Clock::now() < until && !stop_requested_) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!channel_.is_open()) return false;
    if (armed && first_reply && faults.garbage) {
      // Alternate a binary burst and a plausible line with a wrong checksum.
      static constexpr const char* kGarbage[] = {"\x01\x7f\xfe@@ garbage \xff\n", "DONE 1 1 0 0 0 0 0 0*00\n"};
      channel_.write(kGarbage[garbage_sent_++ % 2], deadline_after(1.0));
    }
    const std::string line = protocol::encode(message);
    if (armed && faults.split_frames) {
      std::size_t offset = 0;
      for (std::size_t piece = 1; offset < line.size(); piece = piece % 3 + 1) {
        const auto length = std::min(piece, line.size() - offset);
        channel_.write(std::string_view(line).substr(offset, length), deadline_after(1.0));
        offset += length;
        std::this_thread::sleep_for(std::chrono::microseconds(300));
      }
    } else {
      channel_.write(line, deadline_after(1.0));
    }
  } catch (const RobotError& e) {
    spdlog::info("controller: cannot reply: {}", e.what());
    return false;
  }
  return true;
}

}  // namespace visatec::robot
