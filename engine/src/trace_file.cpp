#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "visatec/engine/trace.hpp"

namespace visatec {

using nlohmann::json;

void write_trace(const Trace& trace, const std::filesystem::path& file) {
  json events = json::array();
  std::set<int> threads;
  for (const auto& e : trace.events) {
    threads.insert(e.thread);
    events.push_back({{"name", e.name},
                      {"cat", e.category},
                      {"ph", "X"},
                      {"ts", e.start_us},
                      {"dur", e.duration_us},
                      {"pid", 1},
                      {"tid", e.thread},
                      {"args", {{"tick", e.tick}}}});
  }
  // Metadata events name the process and the worker lanes in Perfetto.
  events.push_back({{"name", "process_name"}, {"ph", "M"}, {"pid", 1}, {"tid", 0},
                    {"args", {{"name", "visatec " + trace.graph_name}}}});
  for (int t : threads)
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", t},
                      {"args", {{"name", "worker " + std::to_string(t)}}}});
  json edges = json::array();
  for (const auto& e : trace.edges) edges.push_back({{"from", e.from}, {"to", e.to}, {"feedback", e.feedback}});
  json doc = {{"traceEvents", events},
              {"displayTimeUnit", "ms"},
              {"visatec", {{"graph", trace.graph_name}, {"nodes", trace.nodes}, {"edges", edges},
                           {"wall_us", trace.wall_us}}}};
  const auto temporary = file.string() + ".partial";
  if (file.has_parent_path()) {
    std::error_code ec;  // `--trace out/run/trace.json` should not need a mkdir first
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(file.string() + ": cannot write the trace file");
    // Replace invalid UTF-8 (a graph name is free text) rather than throw after the run.
    out << doc.dump(-1, ' ', false, json::error_handler_t::replace) << '\n';
    if (!out) throw std::runtime_error(file.string() + ": writing the trace failed");
  }
  // Renaming last means a reader never sees half a trace.
  std::error_code ec;
  std::filesystem::rename(temporary, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot write the trace file: " + ec.message());
}

Trace read_trace(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the trace file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not a JSON trace: " + e.what());
  }
  const json* events = nullptr;
  if (doc.is_object() && doc.contains("traceEvents") && doc["traceEvents"].is_array()) events = &doc["traceEvents"];
  else if (doc.is_array()) events = &doc;  // the bare-array form of the format
  if (!events) throw std::runtime_error(file.string() + ": a trace needs a 'traceEvents' array");
  Trace trace;
  double first = 0, last = 0;
  bool any = false;
  try {
    for (const auto& e : *events) {
      if (!e.is_object() || e.value("ph", "") != "X") continue;
      TraceEvent ev;
      ev.name = e.value("name", "");
      ev.category = e.value("cat", "");
      ev.start_us = e.at("ts").get<double>();
      ev.duration_us = e.value("dur", 0.0);
      // Integers only: nlohmann's get<int>() of a float out of range is undefined behaviour.
      ev.thread = e.contains("tid") && e["tid"].is_number_integer() ? e["tid"].get<int>() : 0;
      if (e.contains("args") && e["args"].is_object() && e["args"].contains("tick") &&
          e["args"]["tick"].is_number_integer())
        ev.tick = e["args"]["tick"].get<std::int64_t>();
      if (!any || ev.start_us < first) first = ev.start_us;
      if (!any || ev.start_us + ev.duration_us > last) last = ev.start_us + ev.duration_us;
      any = true;
      trace.events.push_back(std::move(ev));
    }
    if (doc.is_object() && doc.contains("visatec")) {
      const auto& meta = doc["visatec"];
      trace.graph_name = meta.value("graph", "");
      trace.wall_us = meta.value("wall_us", 0.0);
      if (meta.contains("nodes")) trace.nodes = meta["nodes"].get<std::vector<std::string>>();
      if (meta.contains("edges"))
        for (const auto& e : meta["edges"])
          trace.edges.push_back({e.at("from").get<std::string>(), e.at("to").get<std::string>(),
                                 e.value("feedback", false)});
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": malformed trace event: " + e.what());
  }
  if (trace.wall_us <= 0 && any) trace.wall_us = last - std::min(first, 0.0);
  return trace;
}

}  // namespace visatec
