#pragma once
// Node: the run-time side of a node type. The engine calls open() once with the
// checked parameters, process() once per tick, and close() once at the end, also
// after a failure, so sinks can flush what they hold.
//
// A node type is a class with a static `NodeSpec spec()` and a default
// constructor; Registry::add<NodeType>() registers it.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

class OpenContext {
 public:
  OpenContext(const NodeSpec& spec, std::string node_id, Params params, std::filesystem::path graph_dir)
      : spec_(&spec), node_id_(std::move(node_id)), params_(std::move(params)), graph_dir_(std::move(graph_dir)) {}
  const NodeSpec& spec() const { return *spec_; }
  const std::string& node_id() const { return node_id_; }
  const Params& params() const { return params_; }
  // Relative paths in parameters are relative to the graph file's folder.
  std::filesystem::path resolve_path(const std::string& path) const;
  const std::filesystem::path& graph_dir() const { return graph_dir_; }

 private:
  const NodeSpec* spec_;
  std::string node_id_;
  Params params_;
  std::filesystem::path graph_dir_;
};

// Per-tick access to inputs and outputs, by port name or by declared index.
class ProcessContext {
 public:
  ProcessContext(const NodeSpec& spec, std::int64_t tick, const Value* inputs, Value* outputs)
      : spec_(&spec), tick_(tick), inputs_(inputs), outputs_(outputs) {}

  std::int64_t tick() const { return tick_; }

  // False for an optional input that is unconnected or empty at this tick.
  bool has(std::string_view input) const { return !input_value(input).empty(); }
  const Value& input_value(std::string_view name) const;
  const Value& input_value(std::size_t index) const { return inputs_[index]; }
  template <class T>
  const T& input(std::string_view name) const {
    return input_value(name).get<T>();
  }

  void output_value(std::string_view name, Value value);
  void output_value(std::size_t index, Value value) { outputs_[index] = std::move(value); }
  template <class T>
  void output(std::string_view name, T value) {
    output_value(name, Value::make<T>(std::move(value)));
  }

  // A source calls this when it has nothing more to give: the run ends after
  // the ticks already in flight.
  void end_of_stream() { end_of_stream_ = true; }
  // Any node may end the run (a servo loop that converged, say).
  void request_stop() { end_of_stream_ = true; }
  bool stop_requested() const { return end_of_stream_; }

 private:
  const NodeSpec* spec_;
  std::int64_t tick_;
  const Value* inputs_;
  Value* outputs_;
  bool end_of_stream_ = false;
};

class Node {
 public:
  virtual ~Node() = default;
  virtual void open(const OpenContext& /*context*/) {}
  virtual void process(ProcessContext& context) = 0;
  virtual void close() {}
};

}  // namespace visatec
