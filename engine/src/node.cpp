#include "visatec/engine/node.hpp"

#include <stdexcept>

namespace visatec {

std::filesystem::path OpenContext::resolve_path(const std::string& path) const {
  return detail::resolve_against(graph_dir_, path);
}

OpenContext::OpenContext(const NodeSpec& spec, std::string node_id, Params params, std::filesystem::path graph_dir)
    : spec_(&spec), node_id_(std::move(node_id)), params_(std::move(params)), graph_dir_(std::move(graph_dir)) {
  if (const OptionsBinding* binding = spec.options_binding()) options_ = binding->bind(params_, graph_dir_);
}

void OpenContext::check_options_type(const std::type_info& type) const {
  const OptionsBinding* binding = spec_->options_binding();
  if (!binding) throw std::logic_error("node type '" + spec_->type() + "' declares no options struct");
  if (binding->type() != type)
    throw std::logic_error("node type '" + spec_->type() + "' declares options of another type than it reads");
}

void ProcessContext::output_value(std::size_t index, Value value) {
  const PortSpec& port = spec_->outputs()[index];
  if (!value.empty() && port.type != kAnyType && value.type() != port.type)
    throw TypeError("output '" + port.name + "' of '" + spec_->type() + "' is declared '" + port.type +
                    "' but got a '" + std::string(value.type()) + "'");
  outputs_[index] = std::move(value);
}

namespace detail {

const Value& input_value(const ProcessContext& context, const void* key) {
  const int i = context.spec_->input_index(key);
  if (i < 0) {
    const auto* port = static_cast<const PortDeclaration*>(key);
    throw std::logic_error("node type '" + context.spec_->type() + "' reads input '" + port->name +
                           "', which its contract does not list (add it to NodeSpec::ports)");
  }
  return context.inputs_[i];
}

void output_value(ProcessContext& context, const void* key, Value value) {
  const int i = context.spec_->output_index(key);
  if (i < 0) {
    const auto* port = static_cast<const PortDeclaration*>(key);
    throw std::logic_error("node type '" + context.spec_->type() + "' writes output '" + port->name +
                           "', which its contract does not list (add it to NodeSpec::ports)");
  }
  // The port's type is T by construction: no name comparison needed.
  context.outputs_[i] = std::move(value);
}

std::filesystem::path resolve_against(const std::filesystem::path& directory, const std::string& path) {
  std::filesystem::path p(path);
  if (p.empty() || p.is_absolute() || directory.empty()) return p;
  return (directory / p).lexically_normal();
}

void throw_param_error(const std::string& name, const std::string& why) {
  throw ParamError("parameter '" + name + "' " + why);
}

}  // namespace detail

}  // namespace visatec
