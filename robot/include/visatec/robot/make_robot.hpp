#pragma once
// make_robot: a Robot from a backend name and a connection string, as the robot
// node and tools configure it.
#include <memory>
#include <string>

#include "visatec/robot/robot.hpp"
#include "visatec/robot/sim_robot.hpp"

namespace visatec::robot {

struct RobotConfig {
  std::string backend = "sim";  // sim | tcp | serial
  std::string connection;       // tcp: host:port; serial: device path; sim: unused
  Pose start;                   // sim only: the controller owns the pose otherwise
  SafetyLimits limits;
  RobotTimeouts timeouts;
  SimMotionModel sim_motion;
};

// Throws RobotError(Config) for an unknown backend or a missing connection.
// tcp and serial connect lazily, on the first call.
std::unique_ptr<Robot> make_robot(const RobotConfig& config);

}  // namespace visatec::robot
