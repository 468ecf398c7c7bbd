#include "visatec/robot/sim_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

namespace visatec::robot {

SimRobot::SimRobot(const Pose& start, const SafetyLimits& limits, SimMotionModel model, RobotTimeouts timeouts)
    : robot_(start, limits), model_(model), timeouts_(timeouts) {}

double SimRobot::motion_duration(const Pose& from, const Pose& to) const {
  double duration = 0;
  if (model_.translation_speed > 0) duration = translation_distance(from, to) / model_.translation_speed;
  if (model_.rotation_speed > 0) duration = std::max(duration, rotation_distance(from, to) / model_.rotation_speed);
  return duration;
}

RobotState SimRobot::move(const Pose& target) {
  const std::string why = robot_.check(target);
  if (!why.empty())
    throw RobotError(ErrorCode::Rejected, "sim robot: motion to " + target.to_string() + " rejected: " + why);
  const double duration = motion_duration(robot_.pose(), target);
  // A motion the timeout could never wait for fails before it starts, as a
  // client would give up on a real robot.
  if (duration > timeouts_.motion_s) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "sim robot: the motion would take %.3g s, over the motion timeout %.3g s",
                  duration, timeouts_.motion_s);
    throw RobotError(ErrorCode::Timeout, buffer);
  }
  if (model_.wait && duration > 0) std::this_thread::sleep_for(std::chrono::duration<double>(duration));
  simulated_time_ += duration;
  return robot_.move_to(target);
}

RobotState SimRobot::move_to(const Pose& wMt) { return move(wMt); }
RobotState SimRobot::move_by(const Pose& tMt_new) { return move(robot_.pose() * tMt_new); }

}  // namespace visatec::robot
