#pragma once
// What flows between the robot node, the camera and the controllers.
#include <cstdint>
#include <string>

#include "visatec/engine/formats/pose.hpp"

namespace visatec {

struct RobotState {
  Pose wMt;                    // tool in world, after the last completed motion
  std::int64_t sequence = 0;   // commands completed so far
  bool moving = false;
  bool last_command_rejected = false;  // the last command broke a safety limit
  std::string message;         // why, when rejected
};

struct RobotCommand {
  enum class Kind { Hold, MoveAbsolute, MoveRelative, Stop };
  Kind kind = Kind::Hold;
  // MoveAbsolute: the tool pose wMt. MoveRelative: the motion in the tool frame
  // (wMt_new = wMt * target).
  Pose target;

  static RobotCommand hold() { return {}; }
  static RobotCommand move_to(const Pose& wMt) { return {Kind::MoveAbsolute, wMt}; }
  static RobotCommand move_by(const Pose& tMt_new) { return {Kind::MoveRelative, tMt_new}; }
};

const char* to_string(RobotCommand::Kind kind);

}  // namespace visatec

VISATEC_VALUE_TYPE(visatec::RobotState, "robot_state")
VISATEC_VALUE_TYPE(visatec::RobotCommand, "robot_command")
