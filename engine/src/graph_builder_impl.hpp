#pragma once
// The graph builder's state: the calls it was given, in order (each with a
// sequence number so diagnostics keep the order of the calls they are about),
// and the checks build() runs over them (builder_nodes.cpp, builder_edges.cpp).
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "visatec/engine/graph_builder.hpp"
#include "names.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec::detail {

using ParamInput = std::variant<ParamValue, Literal>;

struct ParamRequest {
  std::string name;
  ParamInput value;
  std::optional<SourceLocation> where;
  int seq = 0;
  std::optional<SourceLocation> name_where;  // where an unknown name is reported (else `where`)
};

struct NodeRequest {
  std::string id;
  std::string type;  // the registered type to look up, when `own` is null
  std::shared_ptr<const NodeSpec> own;
  bool untyped = false;
  std::optional<SourceLocation> where, type_where, params_where;
  std::vector<ParamRequest> params;
  bool front_end_param_problem = false;
  // Decided when the node is added, so a front end can skip a refused node.
  bool invalid_id = false;
  int duplicate_of = -1;  // the request that took the id first
  int seq = 0;
  int type_seq = 0;  // an unknown type sorts here
  int last_seq = 0;  // its last parameter or report: a missing required parameter sorts after it
};

struct EdgeRequest {
  Connection connection;
  int seq = 0;
  int request = -1;  // the node request it belongs to, or -1: matched by id at build()
};

struct OverrideRequest {
  std::string node, param;
  ParamInput value;
  std::string label;
  std::optional<SourceLocation> where;
  std::vector<Diagnostic> problems;  // a refused override: reported instead of setting anything
};

struct ReportRequest {
  Diagnostic diagnostic;
  int seq = 0;
};

// One build(): the graph taking shape and the diagnostics found so far.
class BuildRun {
 public:
  explicit BuildRun(const GraphBuilder::Impl& impl);
  BuildResult run();

 private:
  struct NodeState {
    int request = -1;
    bool param_problem = false;
    std::set<std::string, std::less<>> given;  // parameters set successfully
  };
  struct PendingEdge {
    const EdgeRequest* request;
    int to = -1;    // node index
    int port = -1;  // input index (-1 when the node is untyped)
  };

  // builder_nodes.cpp
  void add_nodes();
  void add_node(int request_index);
  bool set_param(int node, const ParamRequest& p, const std::string& prefix);
  std::optional<ParamValue> convert(const ParamSpec& spec, const Literal& value, const std::string& node_id,
                                    std::string& why);
  void check_required(int node);
  void apply_overrides();
  void check_node_options();
  // builder_edges.cpp
  void take_edges();
  void take_edge(const EdgeRequest& e, int to);
  void resolve_edges();
  bool read_seed(EdgeDefinition& edge, const EdgeRequest& e, const PortSpec& in, const PortSpec& out);
  void check_required_inputs();
  void check_cycles();

  // Diagnostics found in call order (phase 0) sort by (seq, sub); the others follow as found.
  void error_at(int seq, int sub, SourceLocation at, std::string message, std::vector<std::string> notes = {});
  void error(SourceLocation at, std::string message, std::vector<std::string> notes = {});
  SourceLocation node_location(const NodeRequest& r) const;
  SourceLocation edge_location(const Connection& c) const;

  const GraphBuilder::Impl& impl_;
  GraphDefinition graph_;
  std::vector<NodeState> state_;            // per graph node
  std::vector<int> node_of_request_;        // per node request: its graph node, or -1 when refused
  std::vector<std::string> known_ids_;      // in order, for suggestions
  std::vector<std::set<std::string, std::less<>>> seen_inputs_;  // per graph node
  std::vector<PendingEdge> pending_;        // edges that passed their input's checks
  bool has_untyped_ = false;
  struct Ordered {
    int seq, sub;
    Diagnostic diagnostic;
  };
  std::vector<Ordered> ordered_;
  std::vector<Diagnostic> later_;
};

}  // namespace visatec::detail

namespace visatec {

struct GraphBuilder::Impl {
  explicit Impl(const Registry& r) : registry(&r) {}
  const Registry* registry;
  GraphDefinition graph;  // name, file, params, plugins, run settings
  std::optional<std::filesystem::path> directory;
  std::vector<detail::NodeRequest> nodes;
  std::vector<detail::EdgeRequest> edges;
  std::vector<detail::OverrideRequest> overrides;
  std::vector<detail::ReportRequest> reports;
  int seq = 0;
};

}  // namespace visatec
