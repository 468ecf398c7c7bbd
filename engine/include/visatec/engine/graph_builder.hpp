#pragma once
// GraphBuilder: a graph assembled in code and checked once (after Drake's
// DiagramBuilder). Add nodes by id and type, set their parameters, connect
// output ports to input ports, declare feedback edges with their seeds, then
// build(): either every problem as a diagnostic, or an immutable
// GraphDefinition that run_graph() executes.
//
//   GraphBuilder b(registry);
//   b.add_node("read", "image.Read").param("path", "frames/*.png");
//   b.add_node("blur", "image.GaussianBlur").param("sigma", 2.0);
//   b.connect("read", "image", "blur", "image");
//   BuildResult r = b.build();
//   if (!r.ok()) std::cerr << format_diagnostics(r.diagnostics);
//
// Every check of a graph lives here: node ids and types, parameters (name,
// type, range, choices, required, the node types' own option checks), ports,
// edge types, inputs connected twice or not at all, cycles without a feedback
// edge, feedback seeds. The YAML loader is a front end that records where each
// thing was written and hands it over: a diagnostic carries the location its
// caller gave, or a location-less form for graphs built in code
// ("<builder>:node 'blur': error: ...").
//
// Diagnostics come in the order of the calls they are about (a node, then its
// parameters, then its edges; reports in between keep their place), followed
// by the checks that need the whole graph: overrides, option checks, edge
// resolution, required inputs, cycles.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/graph_definition.hpp"
#include "visatec/engine/literal.hpp"
#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

class Registry;

struct BuildResult {
  std::optional<GraphDefinition> graph;  // set when there are no diagnostics
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return graph.has_value(); }
};

// One edge with everything a front end knows about it.
struct Connection {
  std::string from_node, from_port;  // an output
  std::string to_node, to_port;      // an input
  bool feedback = false;
  // The seed of a feedback edge: a literal read by the input type's
  // TypeInfo::from_literal, or a value of that type.
  std::optional<Literal> seed;
  Value seed_value;
  std::optional<SourceLocation> where;       // the edge: ports, cycles, a missing seed
  std::optional<SourceLocation> from_where;  // where the output is named (else `where`)
  // For front ends: what could not be read about this edge (an unknown key,
  // say), reported after the checks of its input when those pass. With no
  // from_node the edge is left out and its input counts as unconnected.
  std::vector<Diagnostic> problems;
};

class GraphBuilder {
 public:
  class NodeBuilder;

  // The registry must outlive the built graph (its node types are referenced).
  explicit GraphBuilder(const Registry& registry);
  ~GraphBuilder();
  GraphBuilder(GraphBuilder&&) noexcept;
  GraphBuilder& operator=(GraphBuilder&&) noexcept;

  // What the graph carries besides its nodes.
  GraphBuilder& name(std::string name);
  GraphBuilder& description(std::string text);
  // The file the graph was read from. Relative paths in parameters resolve
  // against its folder unless directory() says otherwise.
  GraphBuilder& file(std::filesystem::path file);
  GraphBuilder& directory(std::filesystem::path directory);
  GraphBuilder& graph_param(std::string name, ParamValue value);  // recorded, for tools
  GraphBuilder& plugin(std::filesystem::path library);             // recorded, for tools
  GraphBuilder& prepare(PrepareStep step);                          // recorded, for the CLI
  GraphBuilder& run_settings(GraphRunSettings settings);
  // true: build() checks the graph's structure (node types, parameters,
  // ports, edges, cycles) but runs no code of the node types' libraries: not
  // their own option checks (rules, static checks) nor the parsing of feedback
  // seeds, so no module is loaded. For tools that show a graph (`visatec
  // graph`); run_graph() refuses the result (GraphDefinition::structure_only).
  GraphBuilder& structure_only(bool only = true);

  // A node of a registered type, or of a contract given here (copied into the
  // graph; it needs a factory and is checked as Registry::add_spec would). The
  // id must be an identifier, unique in the graph.
  NodeBuilder add_node(std::string id, std::string_view type, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder add_node(std::string id, NodeSpec spec, std::optional<SourceLocation> where = std::nullopt);
  // A node of a node class (its NodeSpec and default constructor), registered or not.
  template <class NodeType>
  NodeBuilder add_node(std::string id, std::optional<SourceLocation> where = std::nullopt);
  // For front ends: a node whose type could not be read, with the reason
  // reported. It keeps its id (edges naming it are not reported again) and
  // the build fails.
  NodeBuilder add_untyped_node(std::string id, std::optional<SourceLocation> where = std::nullopt);

  // An edge from an output to an input. An edge belongs to the node added
  // last under its target id before the call (so a refused duplicate takes
  // its edges with it); when there is none yet it is matched by id at build().
  GraphBuilder& connect(std::string from_node, std::string from_port, std::string to_node, std::string to_port,
                        std::optional<SourceLocation> where = std::nullopt);
  // A feedback edge: the value of tick t arrives at tick t + 1; `seed` at tick 0.
  GraphBuilder& connect_feedback(std::string from_node, std::string from_port, std::string to_node,
                                 std::string to_port, Literal seed, std::optional<SourceLocation> where = std::nullopt);
  GraphBuilder& connect_feedback(std::string from_node, std::string from_port, std::string to_node,
                                 std::string to_port, Value seed, std::optional<SourceLocation> where = std::nullopt);
  GraphBuilder& connect(Connection connection);

  // A parameter set from outside the graph (the command line's --set): applied
  // after every node's own parameters, in order, checked as they are, and
  // reported with `label: ` in front ("--set 'blur.sigma': ...").
  GraphBuilder& override_param(std::string node, std::string param, ParamValue value, std::string label = {},
                               std::optional<SourceLocation> where = std::nullopt);
  GraphBuilder& override_param(std::string node, std::string param, Literal value, std::string label = {},
                               std::optional<SourceLocation> where = std::nullopt);
  // For front ends: an override whose value could not be read. `problems` are
  // reported in its place and the parameter counts as given.
  GraphBuilder& refused_override(std::string node, std::string param, std::vector<Diagnostic> problems);

  // A problem a front end found itself (its syntax, say): reported in order
  // with the builder's own, and the build fails.
  GraphBuilder& report(Diagnostic diagnostic);

  // Runs every check. The builder stays usable: build() again after more calls.
  BuildResult build() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Returned by add_node(): sets the node's parameters and where its parts were
// written. Valid while its GraphBuilder lives.
class GraphBuilder::NodeBuilder {
 public:
  // A typed value: checked against the declared type (an int is a valid
  // float), range, choices and length.
  NodeBuilder& param(std::string name, ParamValue value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, bool value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, int value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, std::int64_t value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, double value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, const char* value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, std::string value, std::optional<SourceLocation> where = std::nullopt);
  NodeBuilder& param(std::string name, std::vector<double> value, std::optional<SourceLocation> where = std::nullopt);
  // A literal as a graph file writes it, read by the declared type; located
  // at value.where(), its name at `name_where` (default: the value's).
  NodeBuilder& param(std::string name, Literal value, std::optional<SourceLocation> name_where = std::nullopt);

  // Where the type name was written (an unknown type is reported there, in
  // the order of this call) and where a missing required parameter is
  // reported; both default to the node.
  NodeBuilder& type_at(SourceLocation where);
  NodeBuilder& params_at(SourceLocation where);
  // A front end's own problem with this node's parameters: reported in order,
  // and the node's option checks are skipped (they would see defaults).
  NodeBuilder& report(Diagnostic diagnostic);

  const std::string& id() const;
  // False when the id is not an identifier or already taken: the node is
  // reported and left out, so a front end need not read the rest of it.
  bool accepted() const;

 private:
  friend class GraphBuilder;
  NodeBuilder(Impl& impl, std::size_t index) : impl_(&impl), index_(index) {}
  Impl* impl_;
  std::size_t index_;
};

template <class NodeType>
GraphBuilder::NodeBuilder GraphBuilder::add_node(std::string id, std::optional<SourceLocation> where) {
  NodeSpec spec = NodeType::spec();
  if (!spec.make()) spec.factory([] { return std::make_unique<NodeType>(); });
  return add_node(std::move(id), std::move(spec), std::move(where));
}

}  // namespace visatec
