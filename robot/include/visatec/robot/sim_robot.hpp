#pragma once
// SimRobot: the in-process virtual robot (the seed's POV-Ray virtual robot,
// section 5.4, minus the rendering: camera.Sim renders from the state this
// robot reports). Deterministic. A motion is instantaneous, or takes a modelled
// duration from a translation and a rotation speed, which is accounted on a
// simulated clock and, when `wait` is set, also slept.
#include "visatec/robot/robot.hpp"
#include "visatec/robot/virtual_robot.hpp"

namespace visatec::robot {

struct SimMotionModel {
  double translation_speed = 0;  // m/s; 0: instantaneous
  double rotation_speed = 0;     // rad/s; 0: instantaneous
  bool wait = false;             // sleep the modelled duration (for demos; tests leave it off)
};

class SimRobot : public Robot {
 public:
  SimRobot(const Pose& start, const SafetyLimits& limits, SimMotionModel model = {}, RobotTimeouts timeouts = {});

  RobotState move_to(const Pose& wMt) override;
  RobotState move_by(const Pose& tMt_new) override;
  RobotState state() override { return robot_.state(); }
  RobotState stop() override { return robot_.state(); }  // motions complete within the call
  const SafetyLimits& limits() const override { return robot_.limits(); }

  // Modelled duration of a motion between two poses, seconds.
  double motion_duration(const Pose& from, const Pose& to) const;
  // Sum of the modelled durations of every executed motion.
  double simulated_time() const { return simulated_time_; }
  const std::vector<ExecutedMotion>& executed_motions() const { return robot_.executed_motions(); }

 private:
  RobotState move(const Pose& target);

  VirtualRobot robot_;
  SimMotionModel model_;
  RobotTimeouts timeouts_;
  double simulated_time_ = 0;
};

}  // namespace visatec::robot
