#include "visatec/robot/virtual_robot.hpp"

#include "visatec/robot/robot_error.hpp"

namespace visatec::robot {

VirtualRobot::VirtualRobot(const Pose& start, const SafetyLimits& limits) : wMt_(start), limits_(limits) {
  std::string why = limits_.check_self();
  if (!why.empty()) throw RobotError(ErrorCode::Config, "robot safety limits: " + why);
  why = limits_.check_position(start);
  if (!why.empty()) throw RobotError(ErrorCode::Config, "robot start pose " + start.to_string() + ": " + why);
}

RobotState VirtualRobot::state() const {
  RobotState s;
  s.wMt = wMt_;
  s.sequence = sequence();
  return s;
}

Pose VirtualRobot::target_of(const RobotCommand& command) const {
  switch (command.kind) {
    case RobotCommand::Kind::MoveAbsolute: return command.target;
    case RobotCommand::Kind::MoveRelative: return wMt_ * command.target;
    default: return wMt_;
  }
}

RobotState VirtualRobot::move_to(const Pose& target) {
  const std::string why = check(target);
  if (!why.empty()) throw RobotError(ErrorCode::Rejected, "motion to " + target.to_string() + " rejected: " + why);
  ExecutedMotion motion;
  motion.sequence = sequence() + 1;
  motion.from = wMt_;
  motion.to = target;
  log_.push_back(motion);
  wMt_ = target;
  return state();
}

}  // namespace visatec::robot
