#pragma once
// Node: the run-time side of a node type. The engine calls open() once with the
// checked parameters, process() once per tick, and close() once at the end, also
// after a failure, so sinks can flush what they hold.
//
// A node type is a class with a static `NodeSpec spec()` and a default
// constructor; Registry::add<NodeType>() registers it. Its ports are typed
// constants (ports.hpp) and its parameters the fields of an options struct
// (options.hpp): open() reads `context.options<MyOptions>()` and only
// acquires resources, since every check of the options ran when the graph was
// checked.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

class OpenContext {
 public:
  // Binds the options struct when the contract declares one (throws ParamError).
  OpenContext(const NodeSpec& spec, std::string node_id, Params params, std::filesystem::path graph_dir);
  const NodeSpec& spec() const { return *spec_; }
  const std::string& node_id() const { return node_id_; }
  const Params& params() const { return params_; }
  // The options struct filled from the graph's parameters (the contract's
  // NodeSpec::options<Options>()); paths are already resolved.
  template <class Options>
  const Options& options() const {
    check_options_type(typeid(Options));
    return *static_cast<const Options*>(options_.get());
  }
  // Relative paths in parameters are relative to the graph file's folder.
  std::filesystem::path resolve_path(const std::string& path) const;
  const std::filesystem::path& graph_dir() const { return graph_dir_; }

 private:
  void check_options_type(const std::type_info& type) const;
  const NodeSpec* spec_;
  std::string node_id_;
  Params params_;
  std::filesystem::path graph_dir_;
  std::shared_ptr<const void> options_;
};

// Per-tick access to inputs and outputs: through the typed port constants
// (kImage(context), kResult.send(context, value)), or by declared index for
// nodes whose contract is built at run time.
class ProcessContext {
 public:
  ProcessContext(const NodeSpec& spec, std::int64_t tick, const Value* inputs, Value* outputs)
      : spec_(&spec), tick_(tick), inputs_(inputs), outputs_(outputs) {}

  std::int64_t tick() const { return tick_; }

  std::size_t input_count() const { return spec_->inputs().size(); }
  std::size_t output_count() const { return spec_->outputs().size(); }
  const Value& input_value(std::size_t index) const { return inputs_[index]; }
  void output_value(std::size_t index, Value value);

  // A source calls this when it has nothing more to give: the run ends after
  // the ticks already in flight.
  void end_of_stream() { end_of_stream_ = true; }
  // Any node may end the run (a servo loop that converged, say).
  void request_stop() { end_of_stream_ = true; }
  bool stop_requested() const { return end_of_stream_; }

 private:
  friend const Value& detail::input_value(const ProcessContext&, const void*);
  friend void detail::output_value(ProcessContext&, const void*, Value);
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
