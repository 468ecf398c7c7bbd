#pragma once
// Each subcommand family adds itself to the `visatec` app. A callback returns
// the process exit status through CommandResult: 0 ok, 1 runtime failure,
// 2 usage or configuration error.
#include <CLI/CLI.hpp>

namespace visatec::cli {

struct CommandResult {
  int exit_code = 0;
};

// `result.exit_code` is what main() returns after the chosen callback ran.
void add_graph_commands(CLI::App& app, CommandResult& result);  // run, validate, graph
void add_nodes_command(CLI::App& app, CommandResult& result);   // nodes
void add_trace_commands(CLI::App& app, CommandResult& result);  // trace summary|html
void add_sim_commands(CLI::App& app, CommandResult& result);    // sim render
void add_robot_commands(CLI::App& app, CommandResult& result);  // robotd

}  // namespace visatec::cli
