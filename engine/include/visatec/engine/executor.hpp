#pragma once
// Running a checked graph on a oneTBB flow graph.
//
// Ticks: a generator issues tick 0, 1, 2, ...; every node sees every tick once.
// Nodes without ordinary (non-feedback) inputs are triggered by the tick; the
// others run when all their inputs for that tick have arrived (joined by tick).
// A node runs only when its required inputs carry values; otherwise it is
// skipped for that tick and its outputs are empty. A serial node (the default)
// sees ticks in order; a node declared concurrent may run several ticks at once.
// At most `max_in_flight` ticks are in flight, so a fast source cannot flood
// memory. A feedback edge delivers the value of tick t at tick t + 1 and its
// seed at tick 0.
//
// The run ends when a node calls end_of_stream()/request_stop(), after
// `max_ticks`, on an interrupt, or on the first exception, which stops the run
// and is reported with the node id, type and tick. close() runs on every node.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "visatec/engine/graph_definition.hpp"

namespace visatec {

struct RunOptions {
  int threads = 0;            // 0: all cores; 1: everything on one core
  int max_in_flight = 0;      // 0: 2 x threads
  std::int64_t max_ticks = -1;  // < 0: until a node ends the stream
  std::filesystem::path trace_file;  // empty: no trace
  // Polled by the tick generator; set it (from a signal handler, say) to stop
  // issuing ticks. Ticks in flight finish, then the run returns.
  const std::atomic<bool>* interrupt = nullptr;
};

struct RunReport {
  bool ok = true;
  bool interrupted = false;
  std::int64_t ticks = 0;  // ticks issued
  double wall_seconds = 0.0;
  std::string error;       // "node 'x' (type) failed at tick N: ..." when !ok
  std::string error_node;
  std::int64_t error_tick = -1;
};

// Applies the graph's `run:` settings under the explicit options (options win
// where they are set).
RunOptions merge_run_settings(const GraphDefinition& graph, RunOptions options);

// Runs the graph to the end. Never throws for node failures (see RunReport);
// throws std::runtime_error when the trace file cannot be written.
RunReport run_graph(const GraphDefinition& graph, const RunOptions& options);

}  // namespace visatec
