#include "commands.hpp"

namespace visatec::cli {
void add_graph_commands(CLI::App& /*app*/, CommandResult& /*result*/) {}
}  // namespace visatec::cli
