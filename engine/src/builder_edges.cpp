// The builder's checks of edges: the input each edge reaches, the output it
// reads, their types, feedback seeds, required inputs left unconnected and
// cycles without a feedback edge.
#include <algorithm>
#include <set>

#include "graph_builder_impl.hpp"

namespace visatec::detail {

void BuildRun::take_edges() {
  seen_inputs_.assign(graph_.nodes_.size(), {});
  for (const auto& e : impl_.edges) {
    int to = -1;
    if (e.request >= 0) {
      to = node_of_request_[std::size_t(e.request)];
      if (to < 0) continue;  // its node was refused, and reported
    } else {
      to = graph_.node_index(e.connection.to_node);
      if (to < 0) {
        error_at(e.seq, 0, edge_location(e.connection),
                 "edge " + e.connection.from_node + "." + e.connection.from_port + " -> " + e.connection.to_node +
                     "." + e.connection.to_port + ": the graph has no node " + quote(e.connection.to_node) +
                     suggestion(e.connection.to_node, known_ids_));
        continue;
      }
    }
    take_edge(e, to);
  }
}

// The checks of the input an edge reaches, in the order the edges were given.
void BuildRun::take_edge(const EdgeRequest& e, int to) {
  const Connection& c = e.connection;
  const NodeDefinition& node = graph_.nodes_[std::size_t(to)];
  if (!seen_inputs_[std::size_t(to)].insert(c.to_port).second) {
    error_at(e.seq, 0, edge_location(c), "node " + quote(node.id) + ": input " + quote(c.to_port) + " is connected twice");
    return;
  }
  int port = -1;
  if (node.spec) {
    port = node.spec->input_index(c.to_port);
    if (port < 0) {
      std::vector<std::string> names;
      for (const auto& p : node.spec->inputs()) names.push_back(p.name);
      error_at(e.seq, 0, edge_location(c),
               "node " + quote(node.id) + " (" + node.spec->type() + ") has no input " + quote(c.to_port) +
                   suggestion(c.to_port, names) + " (inputs: " + list_names(names) + ")");
      return;
    }
  }
  for (const auto& d : c.problems) error_at(e.seq, 1, d.where, d.message, d.notes);
  if (c.from_node.empty()) return;  // its source could not be read
  pending_.push_back({&e, to, port});
}

void BuildRun::resolve_edges() {
  for (const auto& p : pending_) {
    const Connection& c = p.request->connection;
    const SourceLocation where = edge_location(c);
    const SourceLocation from_where = c.from_where ? *c.from_where : where;
    const std::string to_name = c.to_node + "." + c.to_port;
    const int from = graph_.node_index(c.from_node);
    if (from < 0) {
      error(from_where, "input " + quote(to_name) + " reads from unknown node " + quote(c.from_node) +
                            suggestion(c.from_node, known_ids_));
      continue;
    }
    NodeDefinition& producer = graph_.nodes_[std::size_t(from)];
    NodeDefinition& consumer = graph_.nodes_[std::size_t(p.to)];
    if (!producer.spec || !consumer.spec) continue;  // already reported
    const int out = producer.spec->output_index(c.from_port);
    if (out < 0) {
      std::vector<std::string> names;
      for (const auto& o : producer.spec->outputs()) names.push_back(o.name);
      error(from_where, "node " + quote(c.from_node) + " (" + producer.spec->type() + ") has no output " +
                            quote(c.from_port) + suggestion(c.from_port, names) + " (outputs: " + list_names(names) +
                            ")");
      continue;
    }
    const PortSpec& out_spec = producer.spec->outputs()[std::size_t(out)];
    const PortSpec& in_spec = consumer.spec->inputs()[std::size_t(p.port)];
    if (out_spec.type != in_spec.type && out_spec.type != kAnyType && in_spec.type != kAnyType) {
      error(from_where, "type mismatch: " + c.from_node + "." + c.from_port + " is '" + out_spec.type + "' but " +
                            to_name + " expects '" + in_spec.type + "'");
      continue;
    }
    EdgeDefinition edge{PortRef{from, out}, PortRef{p.to, p.port}, c.feedback, Value(), where};
    const bool has_seed = c.seed.has_value() || !c.seed_value.empty();
    if (c.feedback) {
      if (!has_seed) {
        error(where, "feedback edge " + c.from_node + "." + c.from_port + " -> " + to_name +
                         " has no 'seed:' (the value " + c.to_node + " reads at tick 0)");
        continue;
      }
      if (!read_seed(edge, *p.request, in_spec, out_spec)) continue;
    } else if (has_seed) {
      error(c.seed && c.seed->where() ? *c.seed->where() : where,
            "input " + quote(to_name) + " has a 'seed:' but is not a feedback edge (add 'feedback: true')");
      continue;
    }
    const int index = int(graph_.edges_.size());
    consumer.input_edges[std::size_t(p.port)] = index;
    producer.output_edges[std::size_t(out)].push_back(index);
    graph_.edges_.push_back(std::move(edge));
  }
}

// The seed as a value of the input's type (the output's, for an `any` input).
bool BuildRun::read_seed(EdgeDefinition& edge, const EdgeRequest& e, const PortSpec& in, const PortSpec& out) {
  const Connection& c = e.connection;
  const std::string to_name = c.to_node + "." + c.to_port;
  const std::string& type = in.type == kAnyType ? out.type : in.type;
  const SourceLocation where = c.seed && c.seed->where() ? *c.seed->where() : edge_location(c);
  auto refuse = [&](const std::string& why) {
    error(where, "feedback seed for " + to_name + " is not a valid '" + type + "': " + why);
    return false;
  };
  Value seed = c.seed_value;
  if (c.seed) {
    const TypeInfo* info = impl_.registry->find_type(type);
    if (!info || !info->from_literal) {
      error(where, "feedback edge into " + to_name + ": type '" + type + "' has no YAML form for a seed");
      return false;
    }
    if (graph_.structure_only_) return true;  // the parser may be a module's code: not run
    try {
      seed = info->from_literal(*c.seed);
    } catch (const std::exception& ex) {
      return refuse(ex.what());
    } catch (...) {  // a plugin's parser may throw anything
      return refuse("an unknown exception");
    }
  }
  if (type != kAnyType && seed.type() != type)
    return refuse(seed.empty() ? std::string("it is empty") : "it is a '" + std::string(seed.type()) + "'");
  edge.seed = std::move(seed);
  return true;
}

void BuildRun::check_required_inputs() {
  std::set<std::pair<int, int>> connected;  // (node, input): no nodes x edges scan
  for (const auto& p : pending_) connected.emplace(p.to, p.port);
  for (std::size_t i = 0; i < graph_.nodes_.size(); ++i) {
    const NodeDefinition& node = graph_.nodes_[i];
    if (!node.spec) continue;
    const auto& inputs = node.spec->inputs();
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      const PortSpec& in = inputs[k];
      if (in.optional || connected.count({int(i), int(k)})) continue;
      error(node.where,
            "node " + quote(node.id) + " (" + node.spec->type() + "): required input " + quote(in.name) + " (" +
                in.type + ") is not connected",
            {in.doc.empty() ? "connect it under 'inputs:' as " + in.name + ": NODE.PORT" : in.name + ": " + in.doc});
    }
  }
}

// A cycle of ordinary edges has no tick to start from; show its ports, as
// Drake does for algebraic loops.
void BuildRun::check_cycles() {
  const auto& nodes = graph_.nodes_;
  const auto& edges = graph_.edges_;
  std::vector<std::vector<int>> out_edges(nodes.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (!edges[i].feedback) out_edges[std::size_t(edges[i].from.node)].push_back(int(i));
  std::vector<char> state(nodes.size(), 0);  // 0 new, 1 on the path, 2 done
  std::set<std::vector<int>> reported;
  // Depth-first with an explicit stack: a recursive walk overflowed the
  // stack on a chain of 20000 nodes.
  struct Frame {
    int node;
    std::size_t next = 0;
  };
  std::vector<int> path;  // the edges from the walk's root to the top frame
  for (std::size_t root = 0; root < nodes.size(); ++root) {
    if (state[root] != 0) continue;
    state[root] = 1;
    std::vector<Frame> frames{Frame{int(root)}};
    while (!frames.empty()) {
      const int id = frames.back().node;
      const auto& out = out_edges[std::size_t(id)];
      if (frames.back().next == out.size()) {
        state[std::size_t(id)] = 2;
        frames.pop_back();
        if (!frames.empty()) path.pop_back();
        continue;
      }
      const int e = out[frames.back().next++];
      const int to = edges[std::size_t(e)].to.node;
      char& next_state = state[std::size_t(to)];
      if (next_state == 1) {
        auto start = std::find_if(path.begin(), path.end(), [&](int p) { return edges[std::size_t(p)].from.node == to; });
        std::vector<int> cycle(start, path.end());
        cycle.push_back(e);
        std::string chain;
        std::vector<int> key;
        for (int c : cycle) {
          const EdgeDefinition& edge = edges[std::size_t(c)];
          chain += (chain.empty() ? "" : ", ") + graph_.output_name(edge.from) + " -> " + graph_.input_name(edge.to);
          key.push_back(edge.to.node);
        }
        if (reported.insert(key).second)
          error(edges[std::size_t(cycle.back())].where, "cycle without a feedback edge: " + chain,
                {"mark one edge of the loop `feedback: true` with a `seed:` to carry tick t to tick t+1"});
      } else if (next_state == 0) {
        next_state = 1;
        path.push_back(e);
        frames.push_back(Frame{to});
      }
    }
  }
}

}  // namespace visatec::detail
