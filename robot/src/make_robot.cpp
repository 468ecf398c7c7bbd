#include "visatec/robot/make_robot.hpp"

#include "visatec/robot/line_protocol_robot.hpp"

namespace visatec::robot {

std::unique_ptr<Robot> make_robot(const RobotConfig& config) {
  if (config.backend == "sim") return std::make_unique<SimRobot>(config.start, config.limits, config.sim_motion, config.timeouts);
  if (config.backend == "tcp" || config.backend == "serial") {
    if (config.connection.empty())
      throw RobotError(ErrorCode::Config, "robot backend '" + config.backend + "' needs a connection (" +
                                              (config.backend == "tcp" ? "host:port" : "a device path") + ")");
    auto transport = config.backend == "tcp" ? make_tcp_transport(config.connection) : make_serial_transport(config.connection);
    return std::make_unique<LineProtocolRobot>(std::move(transport), config.limits, config.timeouts);
  }
  throw RobotError(ErrorCode::Config, "unknown robot backend '" + config.backend + "' (sim, tcp or serial)");
}

}  // namespace visatec::robot
