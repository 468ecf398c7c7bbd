#include "visatec/engine/formats/robot_state.hpp"

namespace visatec {

const char* to_string(RobotCommand::Kind kind) {
  switch (kind) {
    case RobotCommand::Kind::Hold: return "hold";
    case RobotCommand::Kind::MoveAbsolute: return "move_to";
    case RobotCommand::Kind::MoveRelative: return "move_by";
    case RobotCommand::Kind::Stop: return "stop";
  }
  return "?";
}

}  // namespace visatec
