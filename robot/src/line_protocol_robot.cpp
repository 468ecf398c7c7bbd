#include "visatec/robot/line_protocol_robot.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace visatec::robot {

namespace {

using protocol::Message;

// The controller said "no session" (its watchdog ended ours): the request was
// not executed, so the client may open a new session and send it again.
class NoSession : public RobotError {
 public:
  using RobotError::RobotError;
};

std::optional<ErrorCode> error_code_of(const Message& message) {
  if (message.fields.empty()) return std::nullopt;
  return protocol::error_from_name(message.fields[0]);
}

std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g s", s);
  return buffer;
}

}  // namespace

LineProtocolRobot::LineProtocolRobot(std::unique_ptr<Transport> transport, const SafetyLimits& limits,
                                     RobotTimeouts timeouts)
    : transport_(std::move(transport)), link_name_(transport_->describe()), limits_(limits), timeouts_(timeouts) {
  const std::string why = limits_.check_self();
  if (!why.empty()) throw RobotError(ErrorCode::Config, link_name_ + ": safety limits: " + why);
}

LineProtocolRobot::~LineProtocolRobot() = default;

void LineProtocolRobot::fail(ErrorCode code, const std::string& what) {
  close_link();
  throw RobotError(code, link_name_ + ": " + what);
}

void LineProtocolRobot::close_link() { channel_.close(); }

std::uint64_t LineProtocolRobot::send(const std::string& verb, std::vector<std::string> fields) {
  Message message{verb, next_id_++, std::move(fields)};
  channel_.write(protocol::encode(message), deadline_after(timeouts_.reply_s));
  return message.id;
}

Message LineProtocolRobot::wait_reply(std::uint64_t id, Clock::time_point deadline, const char* waiting_for) {
  for (;;) {
    const auto line = channel_.read_line(deadline);
    if (!line) fail(ErrorCode::Timeout, std::string("no ") + waiting_for + " before the timeout");
    Message message = decode_line(*line);
    // Replies to requests that already timed out arrive late: skip them.
    if (message.id != 0 && message.id < id) continue;
    if (message.id != id && !(message.id == 0 && message.verb == "ERR"))
      fail(ErrorCode::Protocol, "reply " + message.verb + " to request " + std::to_string(message.id) +
                                    " that was never sent (waiting for " + std::to_string(id) + ")");
    if (message.verb == "ERR") {
      const std::optional<ErrorCode> code = error_code_of(message);
      const std::string text = "controller: " + protocol::join_text(message, 1);
      if (code == ErrorCode::LinkLost) throw NoSession(ErrorCode::LinkLost, link_name_ + ": " + text);
      // A rejection leaves the link healthy; anything else ends the session.
      if (code == ErrorCode::Rejected || code == ErrorCode::Busy || code == ErrorCode::Stopped)
        throw RobotError(*code, link_name_ + ": " + text);
      fail(code.value_or(ErrorCode::Protocol), text);
    }
    return message;
  }
}

Message LineProtocolRobot::decode_line(const std::string& line) {
  try {
    return protocol::decode(line);
  } catch (const RobotError& e) {
    fail(ErrorCode::Protocol, e.what());  // names the link, closes it
  }
}

RobotState LineProtocolRobot::state_from(const Message& message, std::size_t sequence_field, bool moving) {
  if (message.fields.size() <= sequence_field)
    fail(ErrorCode::Protocol, message.verb + " without a sequence number");
  RobotState state;
  try {
    state.sequence = protocol::parse_integer(message.fields[sequence_field]);
    state.wMt = protocol::parse_pose(message, message.verb == "STATE" ? sequence_field + 2 : sequence_field + 1);
  } catch (const RobotError& e) {
    fail(ErrorCode::Protocol, e.what());
  }
  state.moving = moving;
  last_state_ = state;
  return state;
}

void LineProtocolRobot::connect() {
  try {
    ensure_session();
  } catch (const RobotError&) {
    close_link();
    throw;
  }
}

void LineProtocolRobot::ensure_session() {
  if (channel_.is_open()) {
    if (!channel_.peer_closed()) return;
    spdlog::info("{}: the controller closed the link; opening a new session", link_name_);
    close_link();
  }
  open_session();
}

void LineProtocolRobot::open_session() {
  const auto deadline = deadline_after(timeouts_.connect_s);
  channel_ = LineChannel(transport_->open(deadline), link_name_);
  channel_.discard_input();
  const auto hello = send("HELLO", {protocol::kMagic, std::to_string(protocol::kVersion)});
  Message welcome = wait_reply(hello, deadline, "WELCOME to HELLO");
  if (welcome.verb != "WELCOME" || welcome.fields.size() < 2 || welcome.fields[0] != protocol::kMagic)
    fail(ErrorCode::Protocol, "answered HELLO with " + welcome.verb + " instead of WELCOME");
  if (welcome.fields[1] != std::to_string(protocol::kVersion))
    fail(ErrorCode::Version, "speaks protocol version " + welcome.fields[1] + ", this client " +
                                 std::to_string(protocol::kVersion));
  const auto query = send("STATE", {});
  Message state = wait_reply(query, deadline_after(timeouts_.reply_s), "STATE reply");
  if (state.verb != "STATE") fail(ErrorCode::Protocol, "answered STATE with " + state.verb);
  state_from(state, 0, false);
  ++sessions_opened_;
  spdlog::debug("{}: session {} open at {}", link_name_, sessions_opened_, last_state_.wMt.to_string());
}

template <class Call>
static RobotState with_session(LineProtocolRobot& robot, void (LineProtocolRobot::*ensure)(),
                               void (LineProtocolRobot::*close)(), Call call) {
  for (int attempt = 0;; ++attempt) {
    try {
      (robot.*ensure)();
      return call();
    } catch (const NoSession& e) {
      (robot.*close)();
      if (attempt > 0) throw RobotError(ErrorCode::LinkLost, e.what());
      spdlog::info("{}; opening a new session", e.what());
    } catch (const RobotError& e) {
      const auto code = e.code();
      if (code != ErrorCode::Rejected && code != ErrorCode::Busy && code != ErrorCode::Stopped) (robot.*close)();
      throw;
    }
  }
}

RobotState LineProtocolRobot::motion(const std::string& verb, const Pose& argument, const Pose& target) {
  // The client checks before anything is sent; the controller checks again.
  const std::string why = limits_.check_motion(last_state_.wMt, target);
  if (!why.empty())
    throw RobotError(ErrorCode::Rejected, link_name_ + ": motion to " + target.to_string() + " rejected by the client: " + why);
  std::vector<std::string> fields;
  protocol::append_pose(fields, argument);
  const auto id = send(verb, std::move(fields));
  const Message ack = wait_reply(id, deadline_after(timeouts_.reply_s), "acknowledgement of the motion");
  if (ack.verb != "ACK") fail(ErrorCode::Protocol, "answered " + verb + " with " + ack.verb + " instead of ACK");
  const auto motion_deadline = deadline_after(timeouts_.motion_s);
  for (;;) {
    const auto heartbeat_deadline = std::min(motion_deadline, deadline_after(timeouts_.heartbeat_s));
    const auto line = channel_.read_line(heartbeat_deadline);
    if (!line) {
      // Tell the robot to halt before giving up on it (best effort: the link
      // may be what failed).
      try {
        channel_.write(protocol::encode({"STOP", next_id_++, {}}), deadline_after(0.1));
      } catch (const RobotError&) {
      }
      if (Clock::now() >= motion_deadline)
        fail(ErrorCode::Timeout, "motion not done within the motion timeout " + seconds(timeouts_.motion_s));
      fail(ErrorCode::Timeout, "no heartbeat from the controller for " + seconds(timeouts_.heartbeat_s) +
                                   " during a motion (watchdog)");
    }
    const Message message = decode_line(*line);
    if (message.id != 0 && message.id < id) continue;
    if (message.verb == "BEAT" && message.id == id) continue;
    if (message.verb == "ERR") {
      const std::optional<ErrorCode> code = error_code_of(message);
      const std::string text = "controller: " + protocol::join_text(message, 1);
      if (code == ErrorCode::Stopped) throw RobotError(ErrorCode::Stopped, link_name_ + ": " + text);
      fail(code.value_or(ErrorCode::Protocol), text);
    }
    if (message.verb != "DONE" || message.id != id)
      fail(ErrorCode::Protocol, "sent " + message.verb + " " + std::to_string(message.id) + " while request " +
                                    std::to_string(id) + " was moving");
    return state_from(message, 0, false);
  }
}

RobotState LineProtocolRobot::move_to(const Pose& wMt) {
  return with_session(*this, &LineProtocolRobot::ensure_session, &LineProtocolRobot::close_link,
                      [&] { return motion("MOVE_TO", wMt, wMt); });
}

RobotState LineProtocolRobot::move_by(const Pose& tMt_new) {
  return with_session(*this, &LineProtocolRobot::ensure_session, &LineProtocolRobot::close_link,
                      [&] { return motion("MOVE_BY", tMt_new, last_state_.wMt * tMt_new); });
}

RobotState LineProtocolRobot::state() {
  return with_session(*this, &LineProtocolRobot::ensure_session, &LineProtocolRobot::close_link, [&] {
    const auto id = send("STATE", {});
    const Message reply = wait_reply(id, deadline_after(timeouts_.reply_s), "STATE reply");
    if (reply.verb != "STATE" || reply.fields.size() < 2) fail(ErrorCode::Protocol, "answered STATE with " + reply.verb);
    return state_from(reply, 0, reply.fields[1] == "1");
  });
}

void LineProtocolRobot::ping() {
  with_session(*this, &LineProtocolRobot::ensure_session, &LineProtocolRobot::close_link, [&] {
    const auto id = send("PING", {});
    const Message reply = wait_reply(id, deadline_after(timeouts_.reply_s), "PONG to PING");
    if (reply.verb != "PONG") fail(ErrorCode::Protocol, "answered PING with " + reply.verb);
    return last_state_;
  });
}

RobotState LineProtocolRobot::stop() {
  return with_session(*this, &LineProtocolRobot::ensure_session, &LineProtocolRobot::close_link, [&] {
    const auto id = send("STOP", {});
    for (;;) {
      const Message reply = wait_reply(id, deadline_after(timeouts_.reply_s), "STOPPED reply");
      if (reply.verb == "STOPPED") return state_from(reply, 0, false);
      fail(ErrorCode::Protocol, "answered STOP with " + reply.verb);
    }
  });
}

}  // namespace visatec::robot
