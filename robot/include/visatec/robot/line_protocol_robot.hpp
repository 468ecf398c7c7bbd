#pragma once
// LineProtocolRobot: the client side of the robot line protocol, shared by the
// tcp and serial backends; only the way the link is opened differs (Transport).
//
// Every call first makes sure a session is open (connect, HELLO/WELCOME, STATE),
// checks the motion against the client's own limits, sends it and waits for
// ACK, BEATs and DONE. Any failure closes the link and throws a RobotError with
// a message naming the link and the cause; the next call opens a new session.
// A motion whose link failed after it was sent may or may not have executed:
// the next session re-reads the pose from the controller.
#include <memory>
#include <string>

#include "visatec/robot/line_channel.hpp"
#include "visatec/robot/protocol.hpp"
#include "visatec/robot/robot.hpp"

namespace visatec::robot {

class Transport {
 public:
  virtual ~Transport() = default;
  // Opens the link before the deadline; throws RobotError(LinkLost/Timeout/Config).
  virtual UniqueFd open(Clock::time_point deadline) = 0;
  virtual std::string describe() const = 0;  // "tcp 127.0.0.1:5000", "serial /dev/pts/3"
};

// host:port, IPv4 literal or "localhost".
std::unique_ptr<Transport> make_tcp_transport(const std::string& host_port);
// A serial device (or pty slave) in termios raw mode, 8N1, no flow control.
std::unique_ptr<Transport> make_serial_transport(const std::string& device);

class LineProtocolRobot : public Robot {
 public:
  LineProtocolRobot(std::unique_ptr<Transport> transport, const SafetyLimits& limits, RobotTimeouts timeouts = {});
  ~LineProtocolRobot() override;

  RobotState move_to(const Pose& wMt) override;
  RobotState move_by(const Pose& tMt_new) override;
  RobotState state() override;
  RobotState stop() override;
  const SafetyLimits& limits() const override { return limits_; }

  // Opens the session now instead of on the first call.
  void connect();
  // PING/PONG: throws RobotError(Timeout) when the controller does not answer
  // within the reply timeout.
  void ping();
  bool connected() const { return channel_.is_open(); }
  int sessions_opened() const { return sessions_opened_; }
  const std::string& link() const { return link_name_; }

 private:
  void ensure_session();
  void open_session();
  void close_link();
  std::uint64_t send(const std::string& verb, std::vector<std::string> fields);
  // The next reply to `id` before the deadline; skips replies to older ids.
  protocol::Message wait_reply(std::uint64_t id, Clock::time_point deadline, const char* waiting_for);
  protocol::Message decode_line(const std::string& line);
  RobotState motion(const std::string& verb, const Pose& argument, const Pose& target);
  [[noreturn]] void fail(ErrorCode code, const std::string& what);
  RobotState state_from(const protocol::Message& message, std::size_t sequence_field, bool moving);

  std::unique_ptr<Transport> transport_;
  std::string link_name_;
  SafetyLimits limits_;
  RobotTimeouts timeouts_;
  LineChannel channel_;
  std::uint64_t next_id_ = 1;
  int sessions_opened_ = 0;
  RobotState last_state_;
};

}  // namespace visatec::robot
