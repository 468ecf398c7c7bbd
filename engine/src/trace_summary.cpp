#include <cmath>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "visatec/engine/trace.hpp"

namespace visatec {

namespace {
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  std::size_t rank = std::size_t(std::ceil(p * double(sorted.size())));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}
}  // namespace

TraceSummary summarize_trace(const Trace& trace) {
  TraceSummary summary;
  summary.wall_ms = trace.wall_us / 1000.0;
  std::map<std::string, std::vector<double>> durations;
  std::map<std::string, std::string> types;
  std::set<std::int64_t> ticks;
  for (const auto& e : trace.events) {
    durations[e.name].push_back(e.duration_us / 1000.0);
    types[e.name] = e.category;
    ticks.insert(e.tick);
  }
  summary.ticks = std::int64_t(ticks.size());
  std::map<std::string, double> mean;
  for (auto& [name, d] : durations) {
    std::sort(d.begin(), d.end());
    NodeTiming t;
    t.node = name;
    t.type = types[name];
    t.calls = std::int64_t(d.size());
    for (double v : d) t.total_ms += v;
    t.mean_ms = t.total_ms / double(d.size());
    t.p50_ms = percentile(d, 0.50);
    t.p95_ms = percentile(d, 0.95);
    t.max_ms = d.back();
    t.share = summary.wall_ms > 0 ? t.total_ms / summary.wall_ms : 0;
    mean[name] = t.mean_ms;
    summary.nodes.push_back(t);
  }
  std::sort(summary.nodes.begin(), summary.nodes.end(),
            [](const NodeTiming& a, const NodeTiming& b) { return a.total_ms > b.total_ms; });

  // Longest path over ordinary edges, weighted by mean call time (memoised DFS;
  // the loader guarantees these edges form a DAG).
  std::map<std::string, std::vector<std::string>> next;
  std::set<std::string> all(trace.nodes.begin(), trace.nodes.end());
  for (const auto& [name, d] : durations) all.insert(name);
  for (const auto& e : trace.edges)
    if (!e.feedback) next[e.from].push_back(e.to);
  std::map<std::string, std::pair<double, std::string>> best;  // node -> (length from here, successor)
  // Post-order with an explicit stack: a recursive walk overflowed the stack
  // on long chains. A node already on the path (a malformed trace with a
  // cycle) counts as 0, which cuts the cycle.
  struct Frame {
    explicit Frame(std::string id) : node(std::move(id)) {}
    std::string node;
    std::size_t next = 0;
    double tail = 0;
    std::string successor;
  };
  std::set<std::string> on_path;
  auto longest = [&](const std::string& root) -> double {
    if (auto it = best.find(root); it != best.end()) return it->second.first;
    std::vector<Frame> frames{Frame{root}};
    on_path.insert(root);
    while (true) {
      Frame& f = frames.back();
      const auto& successors = next[f.node];
      if (f.next < successors.size()) {
        const std::string m = successors[f.next++];
        if (auto it = best.find(m); it != best.end()) {
          if (it->second.first > f.tail) {
            f.tail = it->second.first;
            f.successor = m;
          }
        } else if (on_path.insert(m).second) {
          frames.push_back(Frame{m});
        }
        continue;
      }
      const double length = (mean.count(f.node) ? mean[f.node] : 0) + f.tail;
      best[f.node] = {length, f.successor};
      on_path.erase(f.node);
      const std::string done = f.node;
      frames.pop_back();
      if (frames.empty()) return length;
      Frame& parent = frames.back();
      if (length > parent.tail) {
        parent.tail = length;
        parent.successor = done;
      }
    }
  };
  std::string start;
  double length = -1;
  for (const auto& n : all) {
    double l = longest(n);
    if (l > length) {
      length = l;
      start = n;
    }
  }
  for (std::string n = start; !n.empty(); n = best[n].second) summary.critical_path.push_back(n);
  summary.critical_path_ms = std::max(0.0, length);
  return summary;
}

std::string format_summary(const TraceSummary& s) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-20s %-26s %7s %10s %9s %9s %9s %9s %7s\n", "node", "type", "calls", "total ms",
                "mean ms", "p50 ms", "p95 ms", "max ms", "share");
  out += line;
  for (const auto& n : s.nodes) {
    std::snprintf(line, sizeof line, "%-20s %-26s %7lld %10.3f %9.3f %9.3f %9.3f %9.3f %6.1f%%\n", n.node.c_str(),
                  n.type.c_str(), static_cast<long long>(n.calls), n.total_ms, n.mean_ms, n.p50_ms, n.p95_ms,
                  n.max_ms, 100.0 * n.share);
    out += line;
  }
  std::snprintf(line, sizeof line, "\nwall time %.3f ms over %lld ticks\n", s.wall_ms, static_cast<long long>(s.ticks));
  out += line;
  std::string path;
  for (const auto& n : s.critical_path) path += (path.empty() ? "" : " -> ") + n;
  std::snprintf(line, sizeof line, "critical path (%.3f ms per tick): ", s.critical_path_ms);
  out += line + (path.empty() ? std::string("(no events)") : path) + "\n";
  return out;
}

}  // namespace visatec
