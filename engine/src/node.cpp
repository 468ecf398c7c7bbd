#include "visatec/engine/node.hpp"

#include <stdexcept>

namespace visatec {

std::filesystem::path OpenContext::resolve_path(const std::string& path) const {
  std::filesystem::path p(path);
  if (p.is_absolute() || graph_dir_.empty()) return p;
  return (graph_dir_ / p).lexically_normal();
}

const Value& ProcessContext::input_value(std::string_view name) const {
  const int i = spec_->input_index(name);
  if (i < 0) throw std::logic_error("node type '" + spec_->type() + "' has no input '" + std::string(name) + "'");
  return inputs_[i];
}

void ProcessContext::output_value(std::string_view name, Value value) {
  const int i = spec_->output_index(name);
  if (i < 0) throw std::logic_error("node type '" + spec_->type() + "' has no output '" + std::string(name) + "'");
  const PortSpec& port = spec_->outputs()[i];
  if (!value.empty() && port.type != kAnyType && value.type() != port.type)
    throw TypeError("output '" + port.name + "' of '" + spec_->type() + "' is declared '" + port.type +
                    "' but got a '" + std::string(value.type()) + "'");
  outputs_[i] = std::move(value);
}

}  // namespace visatec
