#pragma once
// Timing traces: one Chrome trace-event "X" (complete) event per node call,
// name = node id, cat = node type, args.tick, one tid per worker thread. The
// file opens in Perfetto (ui.perfetto.dev) and chrome://tracing. A top-level
// "visatec" object records the graph's nodes and edges so that tools can find
// the critical path.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace visatec {

struct TraceEvent {
  std::string name;  // node id
  std::string category;  // node type
  std::int64_t tick = 0;
  int thread = 0;
  double start_us = 0.0;
  double duration_us = 0.0;
};

struct TraceGraphEdge {
  std::string from;
  std::string to;
  bool feedback = false;
};

struct Trace {
  std::vector<TraceEvent> events;
  std::vector<std::string> nodes;  // ids in graph order
  std::vector<TraceGraphEdge> edges;
  std::string graph_name;
  double wall_us = 0.0;  // the run's wall time
};

void write_trace(const Trace& trace, const std::filesystem::path& file);
// Throws std::runtime_error naming the file for unreadable or malformed JSON.
Trace read_trace(const std::filesystem::path& file);

struct NodeTiming {
  std::string node;
  std::string type;
  std::int64_t calls = 0;
  double total_ms = 0, mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;
  double share = 0;  // total / wall time
};

struct TraceSummary {
  std::vector<NodeTiming> nodes;  // by total time, largest first
  double wall_ms = 0;
  std::int64_t ticks = 0;
  // The chain of ordinary edges with the largest sum of mean call times: the
  // latency floor of one tick however many threads run.
  std::vector<std::string> critical_path;
  double critical_path_ms = 0;
};

TraceSummary summarize_trace(const Trace& trace);
std::string format_summary(const TraceSummary& summary);

}  // namespace visatec
