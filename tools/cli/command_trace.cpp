#include "commands.hpp"

namespace visatec::cli {
void add_trace_commands(CLI::App& /*app*/, CommandResult& /*result*/) {}
}  // namespace visatec::cli
