#pragma once
// RobotError: the one exception every robot backend throws. The code says what
// kind of failure it was, so a caller (the robot node) can treat a rejected
// command differently from a dead link.
#include <stdexcept>
#include <string>

namespace visatec::robot {

enum class ErrorCode {
  Rejected,  // the command broke a safety limit; the robot did not move
  Protocol,  // a garbled or unexpected message; the link was closed
  Timeout,   // no reply, heartbeat or motion-done within the configured time
  LinkLost,  // the connection closed or could not be opened
  Stopped,   // the motion was cancelled by a stop
  Busy,      // the controller is still executing another motion
  Version,   // the controller speaks another protocol version
  Config,    // a bad backend, connection string or limit
};

const char* to_string(ErrorCode code);

class RobotError : public std::runtime_error {
 public:
  RobotError(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace visatec::robot
