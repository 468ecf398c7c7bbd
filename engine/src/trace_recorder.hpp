#pragma once
// Per-thread event buffers for tracing: recording is a push_back into the
// calling thread's own vector, so traced nodes never contend on a lock.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "visatec/engine/trace.hpp"

namespace visatec::detail {

class TraceRecorder {
 public:
  using Clock = std::chrono::steady_clock;

  void record(int node, std::int64_t tick, int thread, Clock::time_point start, Clock::time_point end) {
    buffers_.local().push_back(Raw{node, tick, thread, start, end});
  }

  // Events sorted by start time, times in microseconds since `origin`.
  Trace collect(Clock::time_point origin, const std::vector<std::pair<std::string, std::string>>& names) const {
    Trace trace;
    for (const auto& buffer : buffers_)
      for (const Raw& r : buffer) {
        TraceEvent e;
        e.name = names[std::size_t(r.node)].first;
        e.category = names[std::size_t(r.node)].second;
        e.tick = r.tick;
        e.thread = std::max(0, r.thread);
        e.start_us = std::chrono::duration<double, std::micro>(r.start - origin).count();
        e.duration_us = std::chrono::duration<double, std::micro>(r.end - r.start).count();
        trace.events.push_back(std::move(e));
      }
    std::sort(trace.events.begin(), trace.events.end(),
              [](const TraceEvent& a, const TraceEvent& b) { return a.start_us < b.start_us; });
    return trace;
  }

 private:
  struct Raw {
    int node;
    std::int64_t tick;
    int thread;
    Clock::time_point start, end;
  };
  tbb::enumerable_thread_specific<std::vector<Raw>> buffers_;
};

}  // namespace visatec::detail
