#include "commands.hpp"

namespace visatec::cli {
// `visatec robotd` lands with the robot backends (issue 3).
void add_robot_commands(CLI::App& /*app*/, CommandResult& /*result*/) {}
}  // namespace visatec::cli
