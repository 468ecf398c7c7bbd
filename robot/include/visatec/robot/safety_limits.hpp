#pragma once
// SafetyLimits: what every backend checks before any motion, on the client side
// and again in the controller: the tool position must stay inside a workspace
// box, and one command may move the tool at most max_step_translation metres and
// max_step_rotation radians.
#include <string>

#include <Eigen/Core>

#include "visatec/engine/formats/pose.hpp"

namespace visatec::robot {

struct SafetyLimits {
  Eigen::Vector3d workspace_min{-1.0, -1.0, 0.0};  // metres, world frame
  Eigen::Vector3d workspace_max{1.0, 1.0, 1.5};
  double max_step_translation = 0.1;  // metres per command
  double max_step_rotation = 0.35;    // radians per command (about 20 degrees)

  // Empty when the motion from `from` to `to` is allowed, else why not (names
  // the limit and the values).
  std::string check_motion(const Pose& from, const Pose& to) const;
  // Empty when `pose` lies inside the workspace box.
  std::string check_position(const Pose& pose) const;
  // Empty when the limits themselves make sense (min <= max, steps > 0).
  std::string check_self() const;
};

}  // namespace visatec::robot
