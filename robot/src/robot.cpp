#include "visatec/robot/robot.hpp"

namespace visatec::robot {

RobotState Robot::execute(const RobotCommand& command) {
  switch (command.kind) {
    case RobotCommand::Kind::Hold: return state();
    case RobotCommand::Kind::MoveAbsolute: return move_to(command.target);
    case RobotCommand::Kind::MoveRelative: return move_by(command.target);
    case RobotCommand::Kind::Stop: return stop();
  }
  return state();
}

}  // namespace visatec::robot
