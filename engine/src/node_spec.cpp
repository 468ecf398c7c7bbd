#include "visatec/engine/node_spec.hpp"

#include <algorithm>
#include <stdexcept>

namespace visatec {

const char* to_string(NodeKind kind) {
  switch (kind) {
    case NodeKind::Source: return "source";
    case NodeKind::Transform: return "transform";
    case NodeKind::Sink: return "sink";
  }
  return "?";
}

NodeSpec& NodeSpec::add_input(std::string name, std::string type, std::string doc, bool optional, const void* key) {
  inputs_.push_back(PortSpec{std::move(name), std::move(type), std::move(doc), optional, key});
  return *this;
}

NodeSpec& NodeSpec::add_output(std::string name, std::string type, std::string doc, const void* key) {
  outputs_.push_back(PortSpec{std::move(name), std::move(type), std::move(doc), false, key});
  return *this;
}

NodeSpec& NodeSpec::set_options(const std::vector<ParamSpec>& params, std::shared_ptr<const OptionsBinding> binding) {
  if (options_binding_) throw std::logic_error("node type '" + type_ + "' declares options twice");
  params_.insert(params_.end(), params.begin(), params.end());
  options_binding_ = std::move(binding);
  return *this;
}

NodeSpec& NodeSpec::param_spec(ParamSpec spec) {
  params_.push_back(std::move(spec));
  return *this;
}

std::vector<OptionsCheck::Problem> NodeSpec::check_options(const Params& params,
                                                          const std::filesystem::path& graph_dir) const {
  OptionsCheck check(graph_dir);
  if (load_code_ && deferred_code_checks_) {
    // The rules and checks are code in the module: load it, which attaches the
    // binding to this contract. The hook is copied: loading clears it.
    auto load = load_code_;
    try {
      load();
    } catch (const std::exception& e) {
      check.node_error(std::string("its options cannot be checked: ") + e.what());
      return check.problems();
    }
  }
  // Declared checks: the contract alone says them, no code runs.
  for (const auto& p : params_) {
    if (!(p.existing_path || p.output_file) || !params.has(p.name)) continue;
    const auto* text = std::get_if<std::string>(&params.value(p.name));
    if (!text || text->empty()) continue;
    const std::filesystem::path path = detail::resolve_against(graph_dir, *text);
    std::string why = "'";  // appended, not `"'" + ...`: GCC 12 warns about that (-Wrestrict)
    why += path.string();
    std::error_code ec;
    if (p.existing_path && !std::filesystem::exists(path, ec)) {
      check.error(p.name, why + "' does not exist");
      continue;
    }
    if (!p.output_file) continue;
    if (!p.extensions.empty() &&
        std::find(p.extensions.begin(), p.extensions.end(), path.extension().string()) == p.extensions.end()) {
      why += "' must end in ";
      for (std::size_t i = 0; i < p.extensions.size(); ++i)
        why += (i == 0 ? "" : i + 1 == p.extensions.size() ? " or " : ", ") + p.extensions[i];
      check.error(p.name, std::move(why));
    } else if (std::filesystem::is_directory(path, ec)) {
      check.error(p.name, why + "' is a folder");
    }
  }
  if (!options_binding_) return check.problems();
  std::shared_ptr<const void> bound;
  try {
    bound = options_binding_->bind(params, graph_dir);
  } catch (const std::exception& e) {
    check.node_error(e.what());
    return check.problems();
  }
  try {
    options_binding_->check(bound.get(), check);
  } catch (const std::exception& e) {
    check.node_error(std::string("the check of its options failed: ") + e.what());
  }
  return check.problems();
}

bool NodeSpec::has_code_checks() const {
  if (deferred_) return deferred_code_checks_;
  return options_binding_ && options_binding_->has_checks();
}

NodeSpec& NodeSpec::deferred(std::function<void()> load, bool code_checks) {
  deferred_ = true;
  deferred_code_checks_ = code_checks;
  load_code_ = std::move(load);
  return *this;
}

void NodeSpec::attach_code(const NodeSpec& loaded) {
  if (loaded.inputs_.size() != inputs_.size() || loaded.outputs_.size() != outputs_.size())
    throw std::logic_error("node type '" + type_ + "': the loaded contract has other ports");
  for (std::size_t i = 0; i < inputs_.size(); ++i) inputs_[i].key = loaded.inputs_[i].key;
  for (std::size_t i = 0; i < outputs_.size(); ++i) outputs_[i].key = loaded.outputs_[i].key;
  options_binding_ = loaded.options_binding_;
  load_code_ = nullptr;
}

void NodeSpec::detach_code(std::function<void()> load) {
  for (std::size_t i = 0; i < inputs_.size(); ++i) inputs_[i].key = nullptr;
  for (std::size_t i = 0; i < outputs_.size(); ++i) outputs_[i].key = nullptr;
  options_binding_.reset();
  load_code_ = std::move(load);
}

NodeKind NodeSpec::kind() const {
  if (inputs_.empty()) return NodeKind::Source;
  if (outputs_.empty()) return NodeKind::Sink;
  return NodeKind::Transform;
}

const PortSpec* NodeSpec::find_input(std::string_view name) const {
  int i = input_index(name);
  return i < 0 ? nullptr : &inputs_[i];
}
const PortSpec* NodeSpec::find_output(std::string_view name) const {
  int i = output_index(name);
  return i < 0 ? nullptr : &outputs_[i];
}
const ParamSpec* NodeSpec::find_param(std::string_view name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}
int NodeSpec::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return int(i);
  return -1;
}
int NodeSpec::output_index(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return int(i);
  return -1;
}

}  // namespace visatec
