#include "visatec/engine/testing/node_harness.hpp"

#include <stdexcept>

namespace visatec::testing {

NodeHarness::NodeHarness(const Registry& registry, const std::string& type, std::map<std::string, ParamValue> params,
                         std::filesystem::path graph_dir) {
  spec_ = registry.find_node(type);
  if (!spec_) throw std::invalid_argument("no node type '" + type + "'");
  Params resolved;
  for (const auto& p : spec_->params()) {
    auto it = params.find(p.name);
    if (it != params.end()) {
      std::string why = p.check(it->second);
      if (!why.empty()) throw ParamError(why);
      resolved.set(p.name, it->second);
      params.erase(it);
    } else if (p.default_value) {
      resolved.set(p.name, *p.default_value);
    } else {
      throw ParamError("parameter '" + p.name + "' is required");
    }
  }
  if (!params.empty()) throw ParamError("node type '" + type + "' has no parameter '" + params.begin()->first + "'");
  // What `visatec validate` would refuse never reaches open().
  std::string refused;
  for (const auto& problem : spec_->check_options(resolved, graph_dir)) {
    if (!refused.empty()) refused += "; ";
    if (!problem.param.empty()) refused += "parameter '" + problem.param + "': ";
    refused += problem.message;
  }
  if (!refused.empty()) throw ParamError("node type '" + type + "': " + refused);
  inputs_.resize(spec_->inputs().size());
  outputs_.resize(spec_->outputs().size());
  node_ = spec_->make()();
  node_->open(OpenContext(*spec_, "test", std::move(resolved), std::move(graph_dir)));
}

NodeHarness::~NodeHarness() {
  try {
    close();
  } catch (...) {
  }
}

void NodeHarness::set_input(const std::string& name, Value value) {
  const int i = spec_->input_index(name);
  if (i < 0) throw std::invalid_argument("node type '" + spec_->type() + "' has no input '" + name + "'");
  inputs_[i] = std::move(value);
}

bool NodeHarness::process() {
  for (auto& o : outputs_) o = Value();
  ProcessContext context(*spec_, tick_++, inputs_.data(), outputs_.data());
  node_->process(context);
  return context.stop_requested();
}

const Value& NodeHarness::output_value(const std::string& name) const {
  const int i = spec_->output_index(name);
  if (i < 0) throw std::invalid_argument("node type '" + spec_->type() + "' has no output '" + name + "'");
  return outputs_[i];
}

void NodeHarness::close() {
  if (!closed_) {
    closed_ = true;
    node_->close();
  }
}

}  // namespace visatec::testing
