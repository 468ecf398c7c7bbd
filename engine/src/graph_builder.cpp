// GraphBuilder's calls record what they are given; build() checks it all
// (BuildRun, in builder_nodes.cpp and builder_edges.cpp).
#include <algorithm>

#include "graph_builder_impl.hpp"

namespace visatec {

using detail::EdgeRequest;
using detail::NodeRequest;
using detail::ParamRequest;

GraphBuilder::GraphBuilder(const Registry& registry) : impl_(std::make_unique<Impl>(registry)) {}
GraphBuilder::~GraphBuilder() = default;
GraphBuilder::GraphBuilder(GraphBuilder&&) noexcept = default;
GraphBuilder& GraphBuilder::operator=(GraphBuilder&&) noexcept = default;

GraphBuilder& GraphBuilder::name(std::string name) {
  impl_->graph.name_ = std::move(name);
  return *this;
}
GraphBuilder& GraphBuilder::description(std::string text) {
  impl_->graph.description_ = std::move(text);
  return *this;
}
GraphBuilder& GraphBuilder::file(std::filesystem::path file) {
  impl_->graph.file_ = std::move(file);
  return *this;
}
GraphBuilder& GraphBuilder::directory(std::filesystem::path directory) {
  impl_->directory = std::move(directory);
  return *this;
}
GraphBuilder& GraphBuilder::graph_param(std::string name, ParamValue value) {
  impl_->graph.params_[std::move(name)] = std::move(value);
  return *this;
}
GraphBuilder& GraphBuilder::plugin(std::filesystem::path library) {
  impl_->graph.plugins_.push_back(std::move(library));
  return *this;
}
GraphBuilder& GraphBuilder::prepare(PrepareStep step) {
  impl_->graph.prepare_.push_back(std::move(step));
  return *this;
}

GraphBuilder& GraphBuilder::run_settings(GraphRunSettings settings) {
  impl_->graph.run_ = settings;
  return *this;
}
GraphBuilder& GraphBuilder::structure_only(bool only) {
  impl_->graph.structure_only_ = only;
  return *this;
}

GraphBuilder::NodeBuilder GraphBuilder::add_node(std::string id, std::string_view type,
                                                 std::optional<SourceLocation> where) {
  NodeRequest r;
  r.id = std::move(id);
  r.type = std::string(type);
  r.where = std::move(where);
  r.seq = r.type_seq = r.last_seq = ++impl_->seq;
  r.invalid_id = !detail::is_identifier(r.id);
  for (std::size_t i = 0; i < impl_->nodes.size() && !r.invalid_id; ++i) {
    const NodeRequest& other = impl_->nodes[i];
    if (other.id == r.id && !other.invalid_id && other.duplicate_of < 0) {
      r.duplicate_of = int(i);
      break;
    }
  }
  impl_->nodes.push_back(std::move(r));
  return NodeBuilder(*impl_, impl_->nodes.size() - 1);
}

GraphBuilder::NodeBuilder GraphBuilder::add_node(std::string id, NodeSpec spec, std::optional<SourceLocation> where) {
  NodeBuilder node = add_node(std::move(id), spec.type(), std::move(where));
  impl_->nodes.back().own = std::make_shared<const NodeSpec>(std::move(spec));
  return node;
}

GraphBuilder::NodeBuilder GraphBuilder::add_untyped_node(std::string id, std::optional<SourceLocation> where) {
  NodeBuilder node = add_node(std::move(id), std::string_view(), std::move(where));
  impl_->nodes.back().untyped = true;
  return node;
}

GraphBuilder& GraphBuilder::connect(std::string from_node, std::string from_port, std::string to_node,
                                    std::string to_port, std::optional<SourceLocation> where) {
  Connection c;
  c.from_node = std::move(from_node);
  c.from_port = std::move(from_port);
  c.to_node = std::move(to_node);
  c.to_port = std::move(to_port);
  c.where = std::move(where);
  return connect(std::move(c));
}

GraphBuilder& GraphBuilder::connect_feedback(std::string from_node, std::string from_port, std::string to_node,
                                             std::string to_port, Literal seed, std::optional<SourceLocation> where) {
  Connection c{std::move(from_node), std::move(from_port), std::move(to_node), std::move(to_port), true,
               std::move(seed),      Value(),              std::move(where),   std::nullopt,  {}};
  return connect(std::move(c));
}

GraphBuilder& GraphBuilder::connect_feedback(std::string from_node, std::string from_port, std::string to_node,
                                             std::string to_port, Value seed, std::optional<SourceLocation> where) {
  Connection c{std::move(from_node), std::move(from_port), std::move(to_node), std::move(to_port), true,
               std::nullopt,         std::move(seed),      std::move(where),   std::nullopt,  {}};
  return connect(std::move(c));
}

GraphBuilder& GraphBuilder::connect(Connection connection) {
  EdgeRequest e;
  // The node added last under the target id owns the edge.
  for (std::size_t i = impl_->nodes.size(); i-- > 0;)
    if (impl_->nodes[i].id == connection.to_node) {
      e.request = int(i);
      break;
    }
  e.connection = std::move(connection);
  e.seq = ++impl_->seq;
  impl_->edges.push_back(std::move(e));
  return *this;
}

GraphBuilder& GraphBuilder::override_param(std::string node, std::string param, ParamValue value, std::string label,
                                           std::optional<SourceLocation> where) {
  if (label.empty()) label = "override '" + node + "." + param + "'";
  impl_->overrides.push_back({std::move(node), std::move(param), std::move(value), std::move(label), std::move(where), {}});
  return *this;
}

GraphBuilder& GraphBuilder::override_param(std::string node, std::string param, Literal value, std::string label,
                                           std::optional<SourceLocation> where) {
  if (label.empty()) label = "override '" + node + "." + param + "'";
  impl_->overrides.push_back({std::move(node), std::move(param), std::move(value), std::move(label), std::move(where), {}});
  return *this;
}

GraphBuilder& GraphBuilder::refused_override(std::string node, std::string param, std::vector<Diagnostic> problems) {
  std::string label = "override '" + node + "." + param + "'";
  impl_->overrides.push_back(
      {std::move(node), std::move(param), ParamValue(), std::move(label), std::nullopt, std::move(problems)});
  return *this;
}

GraphBuilder& GraphBuilder::report(Diagnostic diagnostic) {
  impl_->reports.push_back({std::move(diagnostic), ++impl_->seq});
  return *this;
}

BuildResult GraphBuilder::build() const { return detail::BuildRun(*impl_).run(); }

// ---- NodeBuilder ----------------------------------------------------------------

GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, ParamValue value,
                                                            std::optional<SourceLocation> where) {
  NodeRequest& r = impl_->nodes[index_];
  r.params.push_back(ParamRequest{std::move(name), std::move(value), std::move(where), ++impl_->seq, std::nullopt});
  r.last_seq = impl_->seq;
  return *this;
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, bool v, std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(v), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, int v, std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(std::int64_t(v)), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, std::int64_t v,
                                                            std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(v), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, double v, std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(v), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, const char* v,
                                                            std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(std::string(v)), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, std::string v,
                                                            std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(std::move(v)), std::move(w));
}
GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, std::vector<double> v,
                                                            std::optional<SourceLocation> w) {
  return param(std::move(name), ParamValue(std::move(v)), std::move(w));
}

GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::param(std::string name, Literal value,
                                                            std::optional<SourceLocation> name_where) {
  NodeRequest& r = impl_->nodes[index_];
  std::optional<SourceLocation> where = value.where();
  r.params.push_back(
      ParamRequest{std::move(name), std::move(value), std::move(where), ++impl_->seq, std::move(name_where)});
  r.last_seq = impl_->seq;
  return *this;
}

GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::type_at(SourceLocation where) {
  NodeRequest& r = impl_->nodes[index_];
  r.type_where = std::move(where);
  r.type_seq = r.last_seq = ++impl_->seq;
  return *this;
}

GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::params_at(SourceLocation where) {
  impl_->nodes[index_].params_where = std::move(where);
  return *this;
}

GraphBuilder::NodeBuilder& GraphBuilder::NodeBuilder::report(Diagnostic diagnostic) {
  NodeRequest& r = impl_->nodes[index_];
  impl_->reports.push_back({std::move(diagnostic), ++impl_->seq});
  r.last_seq = impl_->seq;
  r.front_end_param_problem = true;
  return *this;
}

const std::string& GraphBuilder::NodeBuilder::id() const { return impl_->nodes[index_].id; }

bool GraphBuilder::NodeBuilder::accepted() const {
  const NodeRequest& r = impl_->nodes[index_];
  return !r.invalid_id && r.duplicate_of < 0;
}

// ---- BuildRun: the order of the checks --------------------------------------------

namespace detail {

BuildRun::BuildRun(const GraphBuilder::Impl& impl) : impl_(impl) {
  graph_ = impl.graph;
  graph_.directory_ = impl.directory ? *impl.directory : graph_.file_.parent_path();
}

BuildResult BuildRun::run() {
  for (const auto& r : impl_.reports) error_at(r.seq, 0, r.diagnostic.where, r.diagnostic.message, r.diagnostic.notes);
  add_nodes();
  take_edges();
  apply_overrides();
  if (!impl_.graph.structure_only_) check_node_options();
  resolve_edges();
  check_required_inputs();
  check_cycles();

  BuildResult result;
  std::stable_sort(ordered_.begin(), ordered_.end(),
                   [](const Ordered& a, const Ordered& b) { return a.seq != b.seq ? a.seq < b.seq : a.sub < b.sub; });
  for (auto& o : ordered_) result.diagnostics.push_back(std::move(o.diagnostic));
  for (auto& d : later_) result.diagnostics.push_back(std::move(d));
  if (result.diagnostics.empty() && has_untyped_)
    for (const auto& n : graph_.nodes_)
      if (!n.spec) result.diagnostics.push_back({n.where, "node " + quote(n.id) + " has no type", {}});
  if (result.diagnostics.empty()) result.graph = std::move(graph_);
  return result;
}

void BuildRun::error_at(int seq, int sub, SourceLocation at, std::string message, std::vector<std::string> notes) {
  ordered_.push_back({seq, sub, Diagnostic{std::move(at), std::move(message), std::move(notes)}});
}

void BuildRun::error(SourceLocation at, std::string message, std::vector<std::string> notes) {
  later_.push_back(Diagnostic{std::move(at), std::move(message), std::move(notes)});
}

SourceLocation BuildRun::node_location(const NodeRequest& r) const {
  return r.where ? *r.where : SourceLocation::unknown("<builder>:node " + quote(r.id));
}

SourceLocation BuildRun::edge_location(const Connection& c) const {
  return c.where ? *c.where
                 : SourceLocation::unknown("<builder>:edge " + c.from_node + "." + c.from_port + " -> " + c.to_node +
                                           "." + c.to_port);
}

}  // namespace detail

}  // namespace visatec
