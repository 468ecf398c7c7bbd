// The builder's checks of nodes and parameters: ids, types, each parameter's
// name, type, range and choices, required parameters, overrides, and the node
// types' own option checks.
#include "graph_builder_impl.hpp"
#include "numbers.hpp"

namespace visatec::detail {

void BuildRun::add_nodes() {
  node_of_request_.assign(impl_.nodes.size(), -1);
  for (std::size_t i = 0; i < impl_.nodes.size(); ++i) add_node(int(i));
}

void BuildRun::add_node(int request_index) {
  const NodeRequest& r = impl_.nodes[std::size_t(request_index)];
  const SourceLocation where = node_location(r);
  if (r.invalid_id) {
    error_at(r.seq, 0, where, "node id " + quote(r.id) + " must be an identifier (letters, digits, _; no dots)");
    return;
  }
  if (r.duplicate_of >= 0) {
    const NodeRequest& first = impl_.nodes[std::size_t(r.duplicate_of)];
    error_at(r.seq, 0, where, "duplicate node id " + quote(r.id), {"first defined at " + to_string(node_location(first))});
    return;
  }
  const int index = int(graph_.nodes_.size());
  node_of_request_[std::size_t(request_index)] = index;
  graph_.index_.emplace(r.id, index);
  known_ids_.push_back(r.id);
  NodeDefinition node;
  node.id = r.id;
  node.where = where;
  NodeState state;
  state.request = request_index;
  state.param_problem = r.front_end_param_problem;
  if (r.own) {
    if (std::string why = contract_problem(*r.own); !why.empty()) {
      error_at(r.type_seq, 0, r.type_where ? *r.type_where : where, "node " + quote(r.id) + ": " + why);
    } else {
      graph_.own_specs_.push_back(r.own);
      node.spec = r.own.get();
    }
  } else if (!r.untyped) {
    node.spec = impl_.registry->find_node(r.type);
    if (!node.spec)
      error_at(r.type_seq, 0, r.type_where ? *r.type_where : where,
               "node " + quote(r.id) + ": unknown node type " + quote(r.type) +
                   suggestion(r.type, impl_.registry->node_type_names()),
               {"`visatec nodes` lists the node types; a plugin's types need `plugins:` or --plugin"});
  }
  has_untyped_ = has_untyped_ || r.untyped;
  if (node.spec) {
    node.input_edges.assign(node.spec->inputs().size(), -1);
    node.output_edges.resize(node.spec->outputs().size());
  }
  graph_.nodes_.push_back(std::move(node));
  state_.push_back(std::move(state));
  if (!graph_.nodes_.back().spec) return;  // its parameters cannot be checked
  for (const auto& p : r.params) {
    if (!set_param(index, p, {})) state_[std::size_t(index)].param_problem = true;
  }
  check_required(index);
}

// Sets one parameter or reports why not. `prefix` is "" for the node's own
// parameters and "LABEL: " for overrides, whose messages differ slightly.
bool BuildRun::set_param(int index, const ParamRequest& p, const std::string& prefix) {
  NodeDefinition& node = graph_.nodes_[std::size_t(index)];
  const NodeSpec& spec = *node.spec;
  const SourceLocation at =
      p.where ? *p.where : SourceLocation::unknown("<builder>:node " + quote(node.id) + " parameter " + quote(p.name));
  auto report_at = [&](const SourceLocation& where, std::string message) {
    if (prefix.empty()) error_at(p.seq, 0, where, std::move(message));
    else error(where, prefix + message);
  };
  auto report = [&](std::string message) { report_at(at, std::move(message)); };
  const ParamSpec* declared = spec.find_param(p.name);
  if (!declared) {
    std::vector<std::string> names;
    for (const auto& ps : spec.params()) names.push_back(ps.name);
    report_at(p.name_where ? *p.name_where : at,
              "node " + quote(node.id) + " (" + spec.type() + ") has no parameter " + quote(p.name) +
                  suggestion(p.name, names) + (prefix.empty() ? " (parameters: " + list_names(names) + ")" : ""));
    // An unknown override leaves the node's own parameters as they are.
    return !prefix.empty();
  }
  std::optional<ParamValue> value;
  if (const auto* literal = std::get_if<Literal>(&p.value)) {
    std::string why;
    value = convert(*declared, *literal, node.id, why);
    if (!value) {
      report(why);
      return false;
    }
  } else {
    value = std::get<ParamValue>(p.value);
  }
  if (std::string why = declared->check(*value); !why.empty()) {
    report((prefix.empty() ? "node " + quote(node.id) + ": " : std::string()) + why);
    return false;
  }
  node.params.set(p.name, std::move(*value));
  node.param_where[p.name] = at;
  state_[std::size_t(index)].given.insert(p.name);
  return true;
}

// A literal read as the declared parameter type; `why` says why not.
std::optional<ParamValue> BuildRun::convert(const ParamSpec& spec, const Literal& n, const std::string& node_id,
                                            std::string& why) {
  auto mismatch = [&](const std::string& got) -> std::optional<ParamValue> {
    why = "node " + quote(node_id) + ": parameter " + quote(spec.name) + " expects " + to_string(spec.type) +
          ", got " + got;
    return std::nullopt;
  };
  if (spec.type == ParamType::FloatList) {
    if (n.is_scalar()) return mismatch("the scalar " + quote(n.as_string()) + " (write a list: [1, 2, 3])");
    if (!n.is_list()) return mismatch(n.kind_name());
    std::vector<double> values;
    for (const auto& item : n.as_list()) {
      if (!item.is_scalar() || !looks_like_float(item.as_string()))
        return mismatch(std::string("a list element ") + (item.is_scalar() ? quote(item.as_string()) : item.kind_name()));
      auto d = parse_float(item.as_string());
      if (!d) return mismatch("the list element " + item.as_string() + " (out of range)");
      values.push_back(*d);
    }
    return ParamValue(std::move(values));
  }
  if (!n.is_scalar()) return mismatch(n.kind_name());
  const std::string& s = n.as_string();
  switch (spec.type) {
    case ParamType::Bool:
      if (is_true(s) || is_false(s)) return ParamValue(is_true(s));
      return mismatch(quote(s));
    case ParamType::Int:
      if (!looks_like_int(s)) return mismatch(quote(s));
      if (auto i = parse_int(s)) return ParamValue(*i);
      return mismatch(quote(s) + " (too large for 64 bits)");
    case ParamType::Float:
      if (!looks_like_float(s)) return mismatch(quote(s));
      if (auto d = parse_float(s)) return ParamValue(*d);
      return mismatch(quote(s) + " (out of range)");
    case ParamType::String: return ParamValue(s);
    case ParamType::FloatList: break;
  }
  return std::nullopt;
}

// Defaults for the parameters not given; a required one without a value (and
// without an override to come) is reported after the node's last parameter.
void BuildRun::check_required(int index) {
  NodeDefinition& node = graph_.nodes_[std::size_t(index)];
  NodeState& state = state_[std::size_t(index)];
  const NodeRequest& r = impl_.nodes[std::size_t(state.request)];
  for (const auto& p : node.spec->params()) {
    if (state.given.count(p.name)) continue;
    if (p.default_value) {
      node.params.set(p.name, *p.default_value);
      continue;
    }
    bool overridden = false;
    for (const auto& o : impl_.overrides) overridden = overridden || (o.node == node.id && o.param == p.name);
    if (overridden) continue;
    error_at(r.last_seq, 1, r.params_where ? *r.params_where : node.where,
             "node " + quote(node.id) + " (" + node.spec->type() + ") needs parameter " + quote(p.name) + " (" +
                 to_string(p.type) + "): " + p.doc);
    state.param_problem = true;
  }
}

void BuildRun::apply_overrides() {
  for (const auto& o : impl_.overrides) {
    const SourceLocation at = o.where ? *o.where : SourceLocation::unknown("<builder>:" + o.label);
    const int index = graph_.node_index(o.node);
    if (!o.problems.empty()) {
      for (const auto& d : o.problems) later_.push_back(d);
      if (index >= 0) state_[std::size_t(index)].param_problem = true;
      continue;
    }
    if (index < 0) {
      error(at, o.label + ": the graph has no node " + quote(o.node) + suggestion(o.node, known_ids_));
      continue;
    }
    if (!graph_.nodes_[std::size_t(index)].spec) continue;  // its type is already reported unknown
    ParamRequest p{o.param, o.value, at, 0, std::nullopt};
    if (!set_param(index, p, o.label + ": ")) state_[std::size_t(index)].param_problem = true;
  }
}

// The node types' own checks of their options (cross-parameter rules, files
// they name), run once every parameter is valid on its own, so a graph that
// builds is one open() accepts.
void BuildRun::check_node_options() {
  for (std::size_t i = 0; i < graph_.nodes_.size(); ++i) {
    const NodeDefinition& node = graph_.nodes_[i];
    // A node whose parameters are already refused would be checked with
    // defaults in their place.
    if (!node.spec || state_[i].param_problem) continue;
    for (const auto& problem : node.spec->check_options(node.params, graph_.directory_)) {
      auto at = node.param_where.find(problem.param);
      std::string message = "node " + quote(node.id) + " (" + node.spec->type() + "): ";
      if (!problem.param.empty()) message += "parameter " + quote(problem.param) + ": ";
      error(at != node.param_where.end() ? at->second : node.where, message + problem.message);
    }
  }
}

}  // namespace visatec::detail
