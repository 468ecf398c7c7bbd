#pragma once
// Robot: one interface for every robot backend (the seed's PACLib "Robotics"
// group: the same calls drive the virtual robot and the real one).
//
// All calls block until the robot has finished or the timeout ran out. Every
// motion is checked against the backend's SafetyLimits before it is sent; a
// rejected motion throws RobotError(ErrorCode::Rejected) and the robot does not
// move. Other failures throw RobotError with their code; after a link failure
// the next call reconnects. A Robot is used from one thread at a time.
#include <memory>

#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/robot/robot_error.hpp"
#include "visatec/robot/safety_limits.hpp"

namespace visatec::robot {

struct RobotTimeouts {
  double connect_s = 1.0;    // opening the link and the version handshake
  double reply_s = 1.0;      // an acknowledgement or a state reply
  double heartbeat_s = 1.0;  // longest silence from the controller during a motion
  double motion_s = 5.0;     // a whole motion, acknowledgement to motion-done
};

class Robot {
 public:
  virtual ~Robot() = default;

  // Moves the tool to wMt (tool in world). Returns the state after the motion.
  virtual RobotState move_to(const Pose& wMt) = 0;
  // Moves the tool by tMt_new, given in the current tool frame: wMt_new = wMt * tMt_new.
  virtual RobotState move_by(const Pose& tMt_new) = 0;
  // The current state, read from the robot.
  virtual RobotState state() = 0;
  // Halts the robot and cancels what is left of any motion.
  virtual RobotState stop() = 0;

  virtual const SafetyLimits& limits() const = 0;

  // Runs one command: hold reads the state, stop stops, moves move.
  RobotState execute(const RobotCommand& command);
};

}  // namespace visatec::robot
