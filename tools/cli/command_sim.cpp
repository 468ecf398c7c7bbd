#include "commands.hpp"

namespace visatec::cli {
// `visatec sim render` lands with the POV-Ray camera (issue 3).
void add_sim_commands(CLI::App& /*app*/, CommandResult& /*result*/) {}
}  // namespace visatec::cli
