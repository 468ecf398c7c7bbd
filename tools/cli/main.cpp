#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.hpp"
#include "visatec/engine/parallel_for.hpp"

int main(int argc, char** argv) {
  visatec::configure_threads_for_sanitizer();
  CLI::App app{"visatec: typed dataflow graphs for robot vision"};
  app.set_version_flag("--version", std::string("visatec ") + VISATEC_VERSION);
  app.require_subcommand(1);
  visatec::cli::CommandResult result;
  visatec::cli::add_graph_commands(app, result);
  visatec::cli::add_nodes_command(app, result);
  visatec::cli::add_trace_commands(app, result);
  visatec::cli::add_sim_commands(app, result);
  visatec::cli::add_robot_commands(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the usage error
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    // The callbacks run inside parse(): anything they let through is one error line, not an abort.
    std::cerr << "visatec: error: " << e.what() << "\n";
    return 1;
  }
  return result.exit_code;
}
