#include "visatec/robot/robot_error.hpp"

namespace visatec::robot {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::Rejected: return "rejected";
    case ErrorCode::Protocol: return "protocol error";
    case ErrorCode::Timeout: return "timeout";
    case ErrorCode::LinkLost: return "link lost";
    case ErrorCode::Stopped: return "stopped";
    case ErrorCode::Busy: return "busy";
    case ErrorCode::Version: return "version mismatch";
    case ErrorCode::Config: return "configuration error";
  }
  return "?";
}

}  // namespace visatec::robot
