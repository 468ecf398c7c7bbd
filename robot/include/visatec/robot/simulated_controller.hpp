#pragma once
// SimulatedController: a robot controller that serves the line protocol on a
// TCP socket (loopback by default) or on a pseudo-terminal, moves a
// VirtualRobot under its own SafetyLimits, and injects link faults for tests.
// `visatec robotd` is this class behind a command line; tests run it in-process
// on a thread (start()/stop()).
//
// One client at a time: a new TCP connection replaces the old one; on a pty a
// HELLO starts a new session. Every motion is checked against the controller's
// limits whatever the client checked; the executed-motion log records each
// motion that really happened.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "visatec/robot/line_channel.hpp"
#include "visatec/robot/protocol.hpp"
#include "visatec/robot/virtual_robot.hpp"

namespace visatec::robot {

// Faults are armed once a session has received `after_messages` messages
// (HELLO counts), so the handshake can succeed first. They re-arm in every
// session, so a client that reconnects gets `after_messages` good messages again.
struct ControllerFaults {
  int after_messages = 0;
  bool drop_link = false;        // drop the link on the next message, without executing it
  bool split_frames = false;     // write every reply in 1..3 byte pieces (must be harmless)
  bool garbage = false;          // send a garbage line before the first reply to each request
  double slow_reply_s = 0;       // wait this long before the first reply to each request
  bool miss_heartbeat = false;   // stop sending BEAT and PONG
  // Below 1: each request (HELLO excepted) gets, with this probability, one of
  // the faults above picked at random, drawn from `seed` (a soak's faults are
  // repeatable). 1: every request gets every fault above.
  double probability = 1;
  std::uint64_t seed = 1;
  bool any() const { return drop_link || split_frames || garbage || slow_reply_s > 0 || miss_heartbeat; }
};

struct ControllerOptions {
  Pose start;
  SafetyLimits limits;
  double motion_duration_s = 0;      // every motion takes this long (BEATs meanwhile)
  double heartbeat_interval_s = 0.1;
  double watchdog_s = 0;             // end a session silent this long; 0: never
  ControllerFaults faults;
  // Called (on the controller thread) after every executed motion.
  std::function<void(const ExecutedMotion&)> on_executed;
};

class SimulatedController {
 public:
  explicit SimulatedController(ControllerOptions options);
  ~SimulatedController();
  SimulatedController(const SimulatedController&) = delete;
  SimulatedController& operator=(const SimulatedController&) = delete;

  // Listens on host:port (port 0: a free one); returns the port. Throws
  // RobotError(LinkLost) when it cannot bind.
  int listen_tcp(const std::string& host = "127.0.0.1", int port = 0);
  // Opens a pseudo-terminal; returns the slave device path clients open.
  std::string open_pty();

  void start();  // serve() on a thread
  void serve();  // until stop()
  void stop();   // thread safe; joins the thread start() made

  std::vector<ExecutedMotion> executed_motions() const;
  RobotState state() const;
  int sessions() const { return sessions_.load(); }
  int garbled_messages() const { return garbled_.load(); }
  int injected_faults() const { return injected_.load(); }

 private:
  struct Motion;
  void serve_tcp();
  void serve_pty();
  // Handles every buffered line; false when the session must end.
  bool handle_input(Clock::time_point now);
  bool handle_message(const protocol::Message& message);
  bool advance_motion(Clock::time_point now);
  bool reply(const protocol::Message& message);
  bool reply_error(std::uint64_t id, ErrorCode code, const std::string& text);
  bool faults_armed() const;
  // The faults in force for `message`: all configured ones, or one drawn at random.
  void draw_faults(const protocol::Message& message);
  void begin_session();
  void end_session(const char* why);
  RobotState state_locked() const;
  void set_motion(std::unique_ptr<Motion> motion);

  ControllerOptions options_;
  ControllerFaults faults_;  // for the request being served
  std::mt19937_64 fault_random_;
  mutable std::mutex mutex_;  // guards robot_ (read by tests while serving)
  VirtualRobot robot_;
  UniqueFd listen_fd_;
  UniqueFd pty_master_;
  UniqueFd pty_slave_keepalive_;  // keeps the pty alive between clients
  std::string pty_path_;
  LineChannel channel_;
  bool session_ = false;
  bool deaf_until_hello_ = false;  // pty after a dropped link: ignore all but HELLO
  int garbage_sent_ = 0;
  bool first_reply_pending_ = false;
  int session_messages_ = 0;
  Clock::time_point last_received_;
  std::unique_ptr<Motion> motion_;  // serve thread only
  std::atomic<bool> moving_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<int> sessions_{0};
  std::atomic<int> garbled_{0};
  std::atomic<int> injected_{0};
  std::thread thread_;
};

}  // namespace visatec::robot
