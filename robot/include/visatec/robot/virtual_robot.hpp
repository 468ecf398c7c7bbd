#pragma once
// VirtualRobot: the kinematic model both the in-process sim backend and the
// simulated controller move: a tool pose wMt that jumps to each commanded pose,
// the safety check, and a log of every motion it executed. One model for both
// means a command sequence gives bit-identical trajectories via sim and via tcp.
#include <cstdint>
#include <string>
#include <vector>

#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/robot/safety_limits.hpp"

namespace visatec::robot {

struct ExecutedMotion {
  std::int64_t sequence = 0;  // 1 for the first executed motion
  Pose from;                  // wMt before
  Pose to;                    // wMt after
};

class VirtualRobot {
 public:
  // Throws RobotError(Config) when the limits are inconsistent or `start` lies
  // outside the workspace.
  VirtualRobot(const Pose& start, const SafetyLimits& limits);

  const Pose& pose() const { return wMt_; }
  std::int64_t sequence() const { return static_cast<std::int64_t>(log_.size()); }
  const SafetyLimits& limits() const { return limits_; }
  RobotState state() const;

  // The pose a command would reach (move_by composes in the tool frame).
  Pose target_of(const RobotCommand& command) const;
  // Empty when moving to `target` is allowed, else the reason.
  std::string check(const Pose& target) const { return limits_.check_motion(wMt_, target); }
  // Moves to `target` after checking it; throws RobotError(Rejected) without
  // moving when a limit is broken.
  RobotState move_to(const Pose& target);

  const std::vector<ExecutedMotion>& executed_motions() const { return log_; }

 private:
  Pose wMt_;
  SafetyLimits limits_;
  std::vector<ExecutedMotion> log_;
};

}  // namespace visatec::robot
