#include "commands.hpp"

namespace visatec::cli {
void add_nodes_command(CLI::App& /*app*/, CommandResult& /*result*/) {}
}  // namespace visatec::cli
