#include "node_reading.hpp"

#include <algorithm>

#include "names.hpp"

namespace visatec::detail {

namespace {

const std::vector<std::string> kNodeKeys{"type", "params", "inputs", "doc"};
const std::vector<std::string> kEdgeKeys{"from", "feedback", "seed"};

bool allowed(const std::vector<std::string>& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

}  // namespace

void NodeReader::read(const YAML::Node& root) {
  root_ = root;
  read_nodes(root["nodes"]);
}

const NodeSpec* NodeReader::spec_of(const std::string& id) const {
  auto it = specs_.find(id);
  return it == specs_.end() ? nullptr : it->second;
}

void NodeReader::read_nodes(const YAML::Node& nodes) {
  if (!nodes) {
    error(root_, "the graph has no 'nodes:' section");
    return;
  }
  if (!nodes.IsMap()) {
    error(doc_.value_location(key_node(root_, "nodes"), nodes),
          std::string("'nodes' must be a map of node id: {type, params, inputs}, not ") + yaml_kind(nodes));
    return;
  }
  if (nodes.size() == 0) error(nodes, "the graph has no nodes");
  for (auto it = nodes.begin(); it != nodes.end(); ++it) read_node(it->first.Scalar(), it->first, it->second);
}

void NodeReader::read_node(const std::string& id, const YAML::Node& key, const YAML::Node& body) {
  const YAML::Node type = body.IsMap() ? body["type"] : YAML::Node();
  const bool typed = type && type.IsScalar();
  GraphBuilder::NodeBuilder node = typed ? builder_.add_node(id, type.Scalar(), doc_.where(key))
                                         : builder_.add_untyped_node(id, doc_.where(key));
  if (!node.accepted()) return;  // a bad or repeated id: reported by the builder
  if (!body.IsMap()) {
    error(body.IsNull() ? key : body, "node " + quote(id) + " must be a map with a 'type:', not " + yaml_kind(body));
    return;
  }
  report_duplicates(body, "node " + quote(id) + ": key ");
  for (auto it = body.begin(); it != body.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!allowed(kNodeKeys, k))
      error(it->first, "node " + quote(id) + ": unknown key " + quote(k) + suggestion(k, kNodeKeys) +
                           " (allowed: " + list_names(kNodeKeys) + ")" +
                           (k == "<<" ? "; YAML merge keys (<<) are not supported, repeat the keys" : ""));
  }
  if (!type) error(key, "node " + quote(id) + " has no 'type:'");
  else if (!typed) error(doc_.value_location(key_node(body, "type"), type), "node " + quote(id) + ": 'type' must be a node type name");
  else node.type_at(doc_.where(type));
  // The declared parameter types say how to read ${...} values; an unknown
  // type is the builder's to report, and its parameters are not read.
  const NodeSpec* spec = typed ? registry_.find_node(type.Scalar()) : nullptr;
  specs_.emplace(id, spec);
  if (spec) read_node_params(node, *spec, body["params"], key_node(body, "params"));
  read_node_inputs(id, body["inputs"], key_node(body, "inputs"));
}

void NodeReader::read_node_params(GraphBuilder::NodeBuilder& node, const NodeSpec& spec, const YAML::Node& params,
                      const YAML::Node& params_key) {
  const std::string& id = node.id();
  if (!params) return;
  if (!params.IsMap()) {
    node.report({doc_.value_location(params_key, params),
                 "node " + quote(id) + ": 'params' must be a map, not " + yaml_kind(params), {}});
    return;
  }
  node.params_at(doc_.where(params));
  for (auto& d : doc_.duplicate_keys(params, "node " + quote(id) + ": parameter ")) node.report(std::move(d));
  const Report report = [&node](Diagnostic d) { node.report(std::move(d)); };
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string name = it->first.Scalar();
    const SourceLocation at = doc_.value_location(it->first, it->second);
    auto value = params_.node_param(it->second, at, spec.find_param(name), report);
    if (!value) continue;
    if (auto* literal = std::get_if<Literal>(&*value)) node.param(name, std::move(*literal), doc_.where(it->first));
    else node.param(name, std::get<ParamValue>(std::move(*value)), at);
  }
}

void NodeReader::read_node_inputs(const std::string& id, const YAML::Node& inputs, const YAML::Node& inputs_key) {
  if (!inputs) return;
  if (!inputs.IsMap()) {
    error(doc_.value_location(inputs_key, inputs),
          "node " + quote(id) + ": 'inputs' must be a map of input: NODE.PORT, not " + yaml_kind(inputs));
    return;
  }
  // What is wrong with an entry goes with its edge: the builder reports it
  // only when the input itself is fine (known, not connected twice).
  for (auto it = inputs.begin(); it != inputs.end(); ++it) {
    const std::string port = it->first.Scalar();
    const std::string input = quote(id + "." + port);
    Connection c;
    c.to_node = id;
    c.to_port = port;
    c.where = doc_.where(it->first);
    auto problem = [&](SourceLocation at, std::string message) { c.problems.push_back({std::move(at), std::move(message), {}}); };
    // Assigning to a YAML::Node that refers to a document node rewrites that
    // node (yaml-cpp's reference semantics), so `ref = ref["from"]` turned a
    // long-form edge shared through an alias into its plain `from` scalar:
    // the second user lost `feedback: true`. Only construct, never assign.
    const YAML::Node entry = it->second;
    if (entry.IsMap()) {
      for (auto& d : doc_.duplicate_keys(entry, "input " + input + ": key ")) c.problems.push_back(std::move(d));
      for (auto k = entry.begin(); k != entry.end(); ++k) {
        const std::string key = k->first.Scalar();
        if (!allowed(kEdgeKeys, key))
          problem(doc_.where(k->first), "input " + input + ": unknown key " + quote(key) +
                                            suggestion(key, kEdgeKeys) + " (allowed: " + list_names(kEdgeKeys) + ")");
      }
      if (const YAML::Node f = entry["feedback"]) {
        if (!f.IsScalar() || (f.Scalar() != "true" && f.Scalar() != "false"))
          problem(doc_.value_location(key_node(entry, "feedback"), f),
                  "input " + input + ": 'feedback' must be true or false");
        else
          c.feedback = f.Scalar() == "true";
      }
      if (const YAML::Node seed = entry["seed"])
        c.seed = doc_.to_literal(seed, doc_.value_location(key_node(entry, "seed"), seed));
    }
    read_reference(c, it->first, entry, input);
    builder_.connect(std::move(c));
  }
}

// NODE.PORT, in short form or under `from:`; an unreadable one leaves the
// connection without a source.
void NodeReader::read_reference(Connection& c, const YAML::Node& key, const YAML::Node& entry, const std::string& input) {
  if (entry.IsMap() && !entry["from"]) {
    c.problems.push_back({doc_.where(entry), "input " + input + " has no 'from: NODE.PORT'", {}});
    return;
  }
  const YAML::Node ref = entry.IsMap() ? entry["from"] : entry;
  if (!ref.IsScalar()) {
    c.problems.push_back({doc_.value_location(key, ref),
                          "input " + input + " must name an output as NODE.PORT, not " + yaml_kind(ref), {}});
    return;
  }
  const std::string text = ref.Scalar();
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    c.problems.push_back({doc_.where(ref), "input " + input + ": " + quote(text) +
                                               " is not an output reference; write NODE.PORT (e.g. read.image)",
                          {}});
    return;
  }
  c.from_node = text.substr(0, dot);
  c.from_port = text.substr(dot + 1);
  c.from_where = doc_.where(ref);
}

}  // namespace visatec::detail
