#include "visatec/engine/graph_loader.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <map>
#include <charconv>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace visatec {

namespace {

const std::vector<std::string> kTopLevelKeys{"graph", "description", "params", "plugins", "nodes", "run"};
const std::vector<std::string> kNodeKeys{"type", "params", "inputs", "doc"};
const std::vector<std::string> kEdgeKeys{"from", "feedback", "seed"};
const std::vector<std::string> kRunKeys{"max_ticks", "threads", "max_in_flight"};
// Bounds for the run settings: beyond them `2 x threads` and the in-flight
// limit would overflow an int, and nobody has a million cores.
constexpr std::int64_t kMaxThreads = 1024;
constexpr std::int64_t kMaxInFlight = 1 << 20;

// A long value (a pasted blob, say) is cut so the message stays readable.
std::string quote(const std::string& s) {
  return "'" + (s.size() > 80 ? s.substr(0, 77) + "..." : s) + "'";
}

std::string suggestion(const std::string& name, const std::vector<std::string>& candidates) {
  std::string near = nearest_name(name, candidates);
  return near.empty() ? std::string() : "; did you mean " + quote(near) + "?";
}

std::string list_names(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

const char* yaml_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

// Numbers are read by hand, in base 10, with overflow detected: yaml-cpp's
// stream conversions read "010" as octal, throw on "1e999", and std::regex
// recurses once per character (a long scalar overflowed the stack).
bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
bool looks_like_int(std::string_view s) {
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  return all_digits(s);
}
bool is_special_float(std::string_view s) {
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF" || s == ".nan" || s == ".NaN" || s == ".NAN";
}
// [-+]? (digits [. digits?] | . digits) ([eE] [-+]? digits)?, or .inf / .nan
bool looks_like_float(std::string_view s) {
  if (is_special_float(s)) return true;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  std::size_t i = 0, digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (!all_digits(s.substr(i))) return false;
    i = s.size();
  }
  return i == s.size();
}
// A whole number in base 10; nullopt when it does not fit 64 bits.
std::optional<std::int64_t> parse_int(std::string_view s) {
  if (!looks_like_int(s)) return std::nullopt;
  if (s[0] == '+') s.remove_prefix(1);
  std::int64_t value = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value, 10);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return value;
}
// A float (looks_like_float); nullopt when it overflows a double.
std::optional<double> parse_float(std::string_view s) {
  if (!looks_like_float(s)) return std::nullopt;
  const bool negative = s[0] == '-';
  if (s[0] == '-' || s[0] == '+') s.remove_prefix(1);
  if (is_special_float(s))
    return s[1] == 'n' || s[1] == 'N' ? std::numeric_limits<double>::quiet_NaN()
                                       : (negative ? -1 : 1) * std::numeric_limits<double>::infinity();
  double value = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // Underflow to zero is fine; overflow is not a number we can use.
    const auto e = s.find_first_of("eE");
    if (e != std::string_view::npos && s.size() > e + 1 && s[e + 1] == '-') return negative ? -0.0 : 0.0;
    return std::nullopt;
  }
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return negative ? -value : value;
}

bool is_true(const std::string& s) { return s == "true" || s == "True" || s == "TRUE"; }
bool is_false(const std::string& s) { return s == "false" || s == "False" || s == "FALSE"; }
// Quoted scalars and explicit !!str scalars are text, whatever they look like.
bool is_text_scalar(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

// A graph parameter or --set value: typed by its YAML form, quoted scalars stay strings.
// `why` says what is wrong when the result is empty.
std::optional<ParamValue> infer_value(const YAML::Node& n, std::string* why = nullptr) {
  auto fail = [&](std::string reason) -> std::optional<ParamValue> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (is_text_scalar(n)) return ParamValue(s);
    if (is_true(s)) return ParamValue(true);
    if (is_false(s)) return ParamValue(false);
    if (looks_like_int(s)) {
      if (auto i = parse_int(s)) return ParamValue(*i);
      return fail("the whole number " + s + " does not fit 64 bits");
    }
    if (looks_like_float(s)) {
      if (auto d = parse_float(s)) return ParamValue(*d);
      return fail("the number " + s + " is out of range");
    }
    return ParamValue(s);
  }
  if (n.IsSequence()) {
    std::vector<double> values;
    for (const auto& item : n) {
      if (!item.IsScalar() || !looks_like_float(item.Scalar()))
        return fail("a list may hold only numbers, not " + (item.IsScalar() ? "'" + item.Scalar() + "'"
                                                                              : std::string(yaml_kind(item))));
      auto d = parse_float(item.Scalar());
      if (!d) return fail("the number " + item.Scalar() + " is out of range");
      values.push_back(*d);
    }
    return ParamValue(std::move(values));
  }
  return fail(std::string("must be a scalar or a list of numbers, not ") + yaml_kind(n));
}

struct PendingEdge {
  EdgeDefinition edge;
  YAML::Node seed;          // the seed literal, when has_seed
  bool has_seed = false;
  SourceLocation seed_where;
  SourceLocation from_where;  // where the NODE.PORT reference stands
};

class Loader {
 public:
  Loader(Registry& registry, const LoadOptions& options, std::string file_name, std::filesystem::path base)
      : registry_(registry), options_(options), file_(std::move(file_name)), base_(std::move(base)) {}

  LoadResult load(const std::string& text) {
    index_lines(text);
    try {
      load_checked(text);
    } catch (const YAML::Exception& e) {
      // A conversion this loader does not guard: still a diagnostic, never a crash.
      error(e.mark, "cannot read this value: " + e.msg);
    } catch (const std::exception& e) {
      fail_file(std::string("cannot load the graph: ") + e.what());
    }
    return finish();
  }

 private:
  void load_checked(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      error(e.mark, "YAML syntax error: " + e.msg);
      return;
    } catch (const YAML::Exception& e) {
      error(e.mark, "YAML error: " + e.msg);
      return;
    }
    if (!root.IsMap()) {
      error(root, root.IsNull() ? "the graph file is empty: expected a map with a 'nodes:' section"
                                : std::string("the graph file must be a map with a 'nodes:' section, not ") +
                                      yaml_kind(root));
      return;
    }
    root_ = root;
    check_duplicate_keys(root, "top-level key ");
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), key) == kTopLevelKeys.end())
        error(it->first, "unknown top-level key " + quote(key) + suggestion(key, kTopLevelKeys) +
                             " (allowed: " + list_names(kTopLevelKeys) + ")");
    }
    if (root["graph"]) graph_.name = scalar_or_error(root, "graph", "'graph' (the graph's name)");
    if (root["description"]) graph_.description = scalar_or_error(root, "description", "'description'");
    read_params(root["params"]);
    apply_graph_overrides();
    load_plugins(root["plugins"]);
    read_run(root["run"]);
    read_nodes(root["nodes"]);
    apply_node_overrides();
    check_node_options();
    resolve_edges();
    check_required_inputs();
    check_cycles();
    return;
  }


 public:
  void fail_file(const std::string& message) {
    diagnostics_.push_back(Diagnostic{SourceLocation{file_, 1, 1}, message, {}});
  }
  LoadResult finish() {
    LoadResult result;
    result.diagnostics = std::move(diagnostics_);
    if (result.diagnostics.empty()) result.graph = std::move(graph_);
    return result;
  }
  GraphDefinition& graph() { return graph_; }

 private:
  // yaml-cpp counts lines at \n (a lone \r is no break for it) and columns
  // in bytes; diagnostics count characters, as editors and GCC do.
  void index_lines(const std::string& text) {
    text_ = &text;
    line_starts_.assign(1, 0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts_.push_back(i + 1);
    // yaml-cpp drops a UTF-8 byte order mark before counting.
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) line_starts_[0] = 3;
  }
  int character_column(const YAML::Mark& m) const {
    if (!text_ || m.line < 0 || std::size_t(m.line) >= line_starts_.size() || m.column < 0) return m.column + 1;
    const std::size_t start = line_starts_[std::size_t(m.line)];
    const std::size_t end = std::min(text_->size(), start + std::size_t(m.column));
    int characters = 0;
    for (std::size_t i = start; i < end; ++i)
      if ((static_cast<unsigned char>((*text_)[i]) & 0xC0) != 0x80) ++characters;  // not a continuation byte
    return characters + 1;
  }
  SourceLocation where(const YAML::Mark& m) const {
    if (m.is_null()) return SourceLocation{file_, 1, 1};
    return SourceLocation{file_, m.line + 1, character_column(m)};
  }
  SourceLocation where(const YAML::Node& n) const { return where(n.Mark()); }
  // An empty value (`sigma:`) carries the mark of the next token, often on a
  // later line: point at its key instead.
  SourceLocation value_location(const YAML::Node& key, const YAML::Node& value) const {
    return !value || value.IsNull() ? where(key) : where(value);
  }
  // The key node of `name` in a map (for positions), or the map itself.
  static YAML::Node key_node(const YAML::Node& map, const std::string& name) {
    if (map.IsMap())
      for (auto it = map.begin(); it != map.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == name) return it->first;
    return map;
  }
  void error(const SourceLocation& at, std::string message, std::vector<std::string> notes = {}) {
    diagnostics_.push_back(Diagnostic{at, std::move(message), std::move(notes)});
  }
  void error(const YAML::Mark& m, std::string message, std::vector<std::string> notes = {}) {
    error(where(m), std::move(message), std::move(notes));
  }
  void error(const YAML::Node& n, std::string message, std::vector<std::string> notes = {}) {
    error(where(n), std::move(message), std::move(notes));
  }
  // Where an override from the command line is reported: the graph's `params:`
  // section if it has one, else the top of the file.
  SourceLocation command_line_location() const {
    return root_["params"] ? where(root_["params"]) : SourceLocation{file_, 1, 1};
  }

  // yaml-cpp keeps both entries of a repeated key and `map[key]` finds only the
  // first, so a second `nodes:` or `sigma:` would be silently ignored.
  void check_duplicate_keys(const YAML::Node& map, const std::string& what) {
    if (!map.IsMap()) return;
    std::map<std::string, SourceLocation> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string key = it->first.Scalar();
      auto [first, inserted] = seen.emplace(key, where(it->first));
      if (!inserted)
        error(it->first, what + quote(key) + " is given twice",
              {"first given at " + first->second.file + ":" + std::to_string(first->second.line) + ":" +
               std::to_string(first->second.column)});
    }
  }

  std::string scalar_or_error(const YAML::Node& map, const std::string& key, const std::string& what) {
    const YAML::Node n = map[key];
    if (!n.IsScalar()) {
      error(value_location(key_node(map, key), n), what + " must be a scalar, not " + yaml_kind(n));
      return {};
    }
    return n.Scalar();
  }

  // ---- graph parameters and ${name} substitution --------------------------
  void read_params(const YAML::Node& params) {
    if (!params) return;
    if (!params.IsMap()) {
      error(value_location(key_node(root_, "params"), params),
            std::string("'params' must be a map of name: value, not ") + yaml_kind(params));
      return;
    }
    for (auto it = params.begin(); it != params.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!is_identifier(name)) {
        error(it->first, "graph parameter name " + quote(name) + " must be an identifier (letters, digits, _)");
        continue;
      }
      if (graph_.params.count(name)) {
        error(it->first, "graph parameter " + quote(name) + " is defined twice");
        continue;
      }
      std::string why;
      auto value = infer_value(it->second, &why);
      if (!value) {
        error(value_location(it->first, it->second), "graph parameter " + quote(name) + ": " + why);
        continue;
      }
      graph_.params[name] = *value;
    }
  }

  static bool split_override(const std::string& text, std::string& name, std::string& value) {
    auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) return false;
    name = text.substr(0, eq);
    value = text.substr(eq + 1);
    return true;
  }

  std::optional<ParamValue> parse_override_value(const std::string& text) {
    try {
      YAML::Node n = YAML::Load(text);
      if (n.IsNull()) return ParamValue(std::string());
      return infer_value(n);
    } catch (const YAML::Exception&) {
      return ParamValue(text);
    }
  }

  void apply_graph_overrides() {
    std::vector<std::string> names;
    for (const auto& [n, v] : graph_.params) names.push_back(n);
    for (const auto& text : options_.overrides) {
      std::string name, value;
      if (!split_override(text, name, value)) {
        error(command_line_location(), "--set " + quote(text) + ": expected NAME=VALUE or NODE.PARAM=VALUE");
        continue;
      }
      if (name.find('.') != std::string::npos) continue;  // a node parameter, applied later
      auto parsed = parse_override_value(value);
      if (!graph_.params.count(name)) {
        error(command_line_location(), "--set " + quote(name) + ": the graph has no parameter " + quote(name) +
                                           suggestion(name, names) + " (graph parameters: " + list_names(names) +
                                           ")");
        continue;
      }
      if (!parsed) {
        error(command_line_location(), "--set " + quote(name) + ": cannot read value " + quote(value));
        continue;
      }
      graph_.params[name] = *parsed;
    }
  }

  // Replaces ${name} in a scalar. A scalar that is exactly "${name}" takes the
  // parameter's own type; inside longer text the value is formatted.
  std::optional<ParamValue> substitute(const YAML::Node& scalar, bool& substituted) {
    substituted = false;
    const std::string text = scalar.Scalar();
    if (text.find("${") == std::string::npos) return std::nullopt;
    // The references "${name}" in order, as (start, length, name); a "${" without
    // its "}" is left as text.
    struct Reference {
      std::size_t start, length;
      std::string name;
    };
    std::vector<Reference> references;
    for (std::size_t at = text.find("${"); at != std::string::npos; at = text.find("${", at)) {
      const std::size_t close = text.find('}', at + 2);
      if (close == std::string::npos) break;
      references.push_back({at, close + 1 - at, text.substr(at + 2, close - at - 2)});
      at = close + 1;
    }
    if (references.empty()) return std::nullopt;
    substituted = true;
    if (references.size() == 1 && references[0].start == 0 && references[0].length == text.size()) {
      auto it = graph_.params.find(references[0].name);
      if (it == graph_.params.end()) {
        unresolved(scalar, references[0].name);
        return std::nullopt;
      }
      return it->second;
    }
    std::string out;
    std::size_t begin = 0;
    bool ok = true;
    for (const auto& r : references) {
      out.append(text, begin, r.start - begin);
      auto it = graph_.params.find(r.name);
      if (it == graph_.params.end()) {
        unresolved(scalar, r.name);
        ok = false;
      } else {
        const auto& v = it->second;
        out += std::holds_alternative<std::string>(v) ? std::get<std::string>(v) : format_param(v);
      }
      begin = r.start + r.length;
    }
    out.append(text, begin, std::string::npos);
    if (!ok) return std::nullopt;
    return ParamValue(out);
  }

  void unresolved(const YAML::Node& at, const std::string& name) {
    std::vector<std::string> names;
    for (const auto& [n, v] : graph_.params) names.push_back(n);
    error(at, "unresolved ${" + name + "}: the graph has no parameter " + quote(name) + suggestion(name, names) +
                  (names.empty() ? " (declare it under 'params:')" : " (graph parameters: " + list_names(names) + ")"));
  }

  // ---- plugins ----------------------------------------------------------------
  void load_plugins(const YAML::Node& plugins) {
    for (const auto& path : options_.plugins) {
      try {
        registry_.load_plugin(path);
        graph_.plugins.push_back(path);
      } catch (const RegistryError& e) {
        error(SourceLocation{file_, 1, 1}, std::string("--plugin: ") + e.what());
      }
    }
    if (!plugins) return;
    if (!plugins.IsSequence()) {
      error(value_location(key_node(root_, "plugins"), plugins), std::string("'plugins' must be a list of library paths, not ") + yaml_kind(plugins));
      return;
    }
    for (const auto& entry : plugins) {
      if (!entry.IsScalar()) {
        error(entry, std::string("a plugin entry must be a path, not ") + yaml_kind(entry));
        continue;
      }
      bool substituted = false;
      auto value = substitute(entry, substituted);
      if (substituted && !value) continue;
      std::string text = value ? (std::holds_alternative<std::string>(*value) ? std::get<std::string>(*value)
                                                                               : format_param(*value))
                               : entry.Scalar();
      std::filesystem::path path(text);
      if (path.is_relative()) path = base_ / path;  // relative to the graph file
      std::error_code exists_error;
      if (!std::filesystem::exists(path, exists_error)) {
        error(entry, "plugin file " + quote(text) + " does not exist (looked for " + path.lexically_normal().string() +
                         "; plugin paths are relative to the graph file)");
        continue;
      }
      try {
        registry_.load_plugin(path);
        graph_.plugins.push_back(path);
      } catch (const RegistryError& e) {
        error(entry, e.what());
      }
    }
  }

  // ---- run settings -----------------------------------------------------------
  void read_run(const YAML::Node& run) {
    if (!run) return;
    if (!run.IsMap()) {
      error(value_location(key_node(root_, "run"), run), std::string("'run' must be a map (max_ticks, threads, max_in_flight), not ") + yaml_kind(run));
      return;
    }
    check_duplicate_keys(run, "run setting ");
    for (auto it = run.begin(); it != run.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(kRunKeys.begin(), kRunKeys.end(), key) == kRunKeys.end()) {
        error(it->first, "unknown run setting " + quote(key) + suggestion(key, kRunKeys) + " (allowed: " +
                             list_names(kRunKeys) + ")");
        continue;
      }
      const YAML::Node& v = it->second;
      const auto at = value_location(it->first, v);
      const std::optional<std::int64_t> parsed = v.IsScalar() ? parse_int(v.Scalar()) : std::nullopt;
      if (!parsed) {
        error(at, "run setting " + quote(key) + " must be a whole number" +
                      (v.IsScalar() && looks_like_int(v.Scalar()) ? " that fits 64 bits" : ""));
        continue;
      }
      const std::int64_t n = *parsed;
      const std::int64_t minimum = key == "max_ticks" ? 0 : 1;
      // Bounds that keep int arithmetic (2 x threads, the in-flight limit) exact.
      const std::int64_t maximum = key == "threads"        ? kMaxThreads
                                   : key == "max_in_flight" ? kMaxInFlight
                                                            : std::numeric_limits<std::int64_t>::max();
      if (n < minimum || n > maximum) {
        error(at, "run setting " + quote(key) + " must be " +
                      (n < minimum ? "at least " + std::to_string(minimum) : "at most " + std::to_string(maximum)));
        continue;
      }
      if (key == "max_ticks") graph_.run.max_ticks = n;
      if (key == "threads") graph_.run.threads = int(n);
      if (key == "max_in_flight") graph_.run.max_in_flight = int(n);
    }
  }

  // ---- nodes --------------------------------------------------------------------
  void read_nodes(const YAML::Node& nodes) {
    if (!nodes) {
      error(root_, "the graph has no 'nodes:' section");
      return;
    }
    if (!nodes.IsMap()) {
      error(value_location(key_node(root_, "nodes"), nodes), std::string("'nodes' must be a map of node id: {type, params, inputs}, not ") + yaml_kind(nodes));
      return;
    }
    if (nodes.size() == 0) error(nodes, "the graph has no nodes");
    std::map<std::string, SourceLocation> seen;
    for (auto it = nodes.begin(); it != nodes.end(); ++it) {
      const std::string id = it->first.Scalar();
      if (!is_identifier(id)) {
        error(it->first, "node id " + quote(id) + " must be an identifier (letters, digits, _; no dots)");
        continue;
      }
      if (auto s = seen.find(id); s != seen.end()) {
        error(it->first, "duplicate node id " + quote(id),
              {"first defined at " + s->second.file + ":" + std::to_string(s->second.line) + ":" +
               std::to_string(s->second.column)});
        continue;
      }
      seen[id] = where(it->first);
      read_node(id, it->first, it->second);
    }
  }

  void read_node(const std::string& id, const YAML::Node& key, const YAML::Node& body) {
    NodeDefinition node;
    node.id = id;
    node.where = where(key);
    node_keys_.emplace(id, key);  // never `map[id] = key`: see read_node_inputs
    if (!body.IsMap()) {
      error(body.IsNull() ? key : body, "node " + quote(id) + " must be a map with a 'type:', not " + yaml_kind(body));
      known_ids_.push_back(id);
      graph_.nodes.push_back(std::move(node));
      return;
    }
    check_duplicate_keys(body, "node " + quote(id) + ": key ");
    for (auto it = body.begin(); it != body.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (std::find(kNodeKeys.begin(), kNodeKeys.end(), k) == kNodeKeys.end())
        error(it->first, "node " + quote(id) + ": unknown key " + quote(k) + suggestion(k, kNodeKeys) +
                             " (allowed: " + list_names(kNodeKeys) + ")" +
                             (k == "<<" ? "; YAML merge keys (<<) are not supported, repeat the keys" : ""));
    }
    known_ids_.push_back(id);
    const YAML::Node type = body["type"];
    if (!type) {
      error(key, "node " + quote(id) + " has no 'type:'");
    } else if (!type.IsScalar()) {
      error(value_location(key_node(body, "type"), type), "node " + quote(id) + ": 'type' must be a node type name");
    } else {
      node.spec = registry_.find_node(type.Scalar());
      if (!node.spec)
        error(type, "node " + quote(id) + ": unknown node type " + quote(type.Scalar()) +
                        suggestion(type.Scalar(), registry_.node_type_names()),
              {"`visatec nodes` lists the node types; a plugin's types need `plugins:` or --plugin"});
    }
    if (node.spec) {
      const std::size_t before = diagnostics_.size();
      read_node_params(node, key, body["params"], key_node(body, "params"));
      if (diagnostics_.size() > before) nodes_with_param_errors_.insert(node.id);
    }
    read_node_inputs(node, body["inputs"], key_node(body, "inputs"));
    graph_.nodes.push_back(std::move(node));
  }

  // Converts a YAML value to the declared parameter type, or reports why not.
  // `at` is where a mismatch is reported (the value, or its key when empty).
  std::optional<ParamValue> convert_param(const ParamSpec& spec, const YAML::Node& n, const std::string& node_id,
                                          const SourceLocation& at) {
    const std::string what = "node " + quote(node_id) + ": parameter " + quote(spec.name);
    auto mismatch = [&](const std::string& got) {
      error(at, what + " expects " + to_string(spec.type) + ", got " + got);
      return std::nullopt;
    };
    if (spec.type == ParamType::FloatList) {
      if (n.IsScalar()) {
        bool substituted = false;
        auto v = substitute(n, substituted);
        if (substituted) return v ? std::optional<ParamValue>(*v) : std::nullopt;
        return mismatch("the scalar " + quote(n.Scalar()) + " (write a list: [1, 2, 3])");
      }
      if (!n.IsSequence()) return mismatch(yaml_kind(n));
      std::vector<double> values;
      for (const auto& item : n) {
        bool substituted = false;
        std::optional<ParamValue> v = item.IsScalar() ? substitute(item, substituted) : std::nullopt;
        if (substituted) {
          if (!v) return std::nullopt;
          if (auto* d = std::get_if<double>(&*v)) values.push_back(*d);
          else if (auto* i = std::get_if<std::int64_t>(&*v)) values.push_back(double(*i));
          else return mismatch("a list element " + format_param(*v));
          continue;
        }
        if (!item.IsScalar() || !looks_like_float(item.Scalar()))
          return mismatch(std::string("a list element ") + (item.IsScalar() ? quote(item.Scalar()) : yaml_kind(item)));
        auto d = parse_float(item.Scalar());
        if (!d) return mismatch("the list element " + item.Scalar() + " (out of range)");
        values.push_back(*d);
      }
      return ParamValue(std::move(values));
    }
    if (!n.IsScalar()) return mismatch(yaml_kind(n));
    bool substituted = false;
    auto sub = substitute(n, substituted);
    if (substituted) {
      if (!sub) return std::nullopt;
      // A string from substitution is parsed as the declared type.
      if (auto* s = std::get_if<std::string>(&*sub); s && spec.type != ParamType::String) {
        try {
          YAML::Node reparsed = YAML::Load(*s);
          auto inferred = infer_value(reparsed);
          if (inferred) sub = *inferred;
        } catch (const YAML::Exception&) {
          // Not YAML ("[1," say): it stays a string and check() names the mismatch.
        }
      }
      if (spec.type == ParamType::String && !std::holds_alternative<std::string>(*sub))
        return ParamValue(format_param(*sub));  // e.g. a numeric graph parameter used as text
      return sub;
    }
    const std::string s = n.Scalar();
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

  void read_node_params(NodeDefinition& node, const YAML::Node& key, const YAML::Node& params,
                        const YAML::Node& params_key) {
    const NodeSpec& spec = *node.spec;
    std::vector<std::string> names;
    for (const auto& p : spec.params()) names.push_back(p.name);
    std::set<std::string> given;
    if (params && !params.IsMap()) {
      error(value_location(params_key, params), "node " + quote(node.id) + ": 'params' must be a map, not " +
                                                    yaml_kind(params));
    } else if (params) {
      check_duplicate_keys(params, "node " + quote(node.id) + ": parameter ");
      for (auto it = params.begin(); it != params.end(); ++it) {
        const std::string name = it->first.Scalar();
        const ParamSpec* p = spec.find_param(name);
        if (!p) {
          error(it->first, "node " + quote(node.id) + " (" + spec.type() + ") has no parameter " + quote(name) +
                               suggestion(name, names) + " (parameters: " + list_names(names) + ")");
          continue;
        }
        auto value = convert_param(*p, it->second, node.id, value_location(it->first, it->second));
        if (!value) continue;
        if (std::string why = p->check(*value); !why.empty()) {
          error(value_location(it->first, it->second), "node " + quote(node.id) + ": " + why);
          continue;
        }
        given.insert(name);
        node.params.set(name, *value);
        node.param_where[name] = value_location(it->first, it->second);
      }
    }
    for (const auto& p : spec.params()) {
      if (given.count(p.name)) continue;
      if (p.default_value) {
        node.params.set(p.name, *p.default_value);
      } else if (!has_node_override(node.id, p.name)) {
        error(params && params.IsMap() ? where(params) : where(key), "node " + quote(node.id) + " (" + spec.type() + ") needs parameter " +
                                         quote(p.name) + " (" + to_string(p.type) + "): " + p.doc);
      }
    }
  }

  bool has_node_override(const std::string& node, const std::string& param) const {
    for (const auto& text : options_.overrides) {
      auto eq = text.find('=');
      if (eq != std::string::npos && text.substr(0, eq) == node + "." + param) return true;
    }
    return false;
  }

  void apply_node_overrides() {
    for (const auto& text : options_.overrides) {
      std::string name, value;
      if (!split_override(text, name, value)) continue;
      auto dot = name.find('.');
      if (dot == std::string::npos) continue;
      const std::string node_id = name.substr(0, dot), param = name.substr(dot + 1);
      NodeDefinition* node = nullptr;
      for (auto& n : graph_.nodes)
        if (n.id == node_id) node = &n;
      if (!node) {
        error(command_line_location(),
              "--set " + quote(name) + ": the graph has no node " + quote(node_id) + suggestion(node_id, known_ids_));
        continue;
      }
      if (!node->spec) continue;  // its type is already reported unknown
      const ParamSpec* p = node->spec->find_param(param);
      if (!p) {
        std::vector<std::string> names;
        for (const auto& ps : node->spec->params()) names.push_back(ps.name);
        error(command_line_location(), "--set " + quote(name) + ": node " + quote(node_id) + " (" +
                                           node->spec->type() + ") has no parameter " + quote(param) +
                                           suggestion(param, names));
        continue;
      }
      YAML::Node n;
      try {
        n = YAML::Load(value);
      } catch (const YAML::Exception&) {
        n = YAML::Node(value);
      }
      if (n.IsNull()) n = YAML::Node(std::string());
      const std::size_t before = diagnostics_.size();
      auto converted = convert_param(*p, n, node_id, command_line_location());
      if (diagnostics_.size() > before) {
        nodes_with_param_errors_.insert(node_id);
        // Re-home the message on the command line, where the value came from.
        for (std::size_t i = before; i < diagnostics_.size(); ++i) {
          diagnostics_[i].where = command_line_location();
          diagnostics_[i].message = "--set " + quote(name) + ": " + diagnostics_[i].message;
        }
        continue;
      }
      if (!converted) continue;
      if (std::string why = p->check(*converted); !why.empty()) {
        nodes_with_param_errors_.insert(node_id);
        error(command_line_location(), "--set " + quote(name) + ": " + why);
        continue;
      }
      node->params.set(param, *converted);
      node->param_where[param] = command_line_location();
    }
  }

  // The node types' own checks of their options (cross-parameter rules, files
  // they name), run once every parameter is valid on its own, so `validate`
  // refuses what open() would.
  void check_node_options() {
    for (const auto& node : graph_.nodes) {
      // A node whose parameters are already refused would be checked with
      // defaults in their place.
      if (!node.spec || nodes_with_param_errors_.count(node.id)) continue;
      for (const auto& problem : node.spec->check_options(node.params, base_)) {
        auto at = node.param_where.find(problem.param);
        const SourceLocation where = at != node.param_where.end() ? at->second : node.where;
        std::string message = "node " + quote(node.id) + " (" + node.spec->type() + "): ";
        if (!problem.param.empty()) message += "parameter " + quote(problem.param) + ": ";
        error(where, message + problem.message);
      }
    }
  }

  // ---- inputs and edges --------------------------------------------------------------
  void read_node_inputs(NodeDefinition& node, const YAML::Node& inputs, const YAML::Node& inputs_key) {
    if (!inputs) return;
    if (!inputs.IsMap()) {
      error(value_location(inputs_key, inputs), "node " + quote(node.id) + ": 'inputs' must be a map of input: NODE.PORT, not " +
                        yaml_kind(inputs));
      return;
    }
    std::vector<std::string> input_names;
    if (node.spec)
      for (const auto& p : node.spec->inputs()) input_names.push_back(p.name);
    std::set<std::string> seen;
    for (auto it = inputs.begin(); it != inputs.end(); ++it) {
      const std::string port = it->first.Scalar();
      if (seen.count(port)) {
        error(it->first, "node " + quote(node.id) + ": input " + quote(port) + " is connected twice");
        continue;
      }
      seen.insert(port);
      if (node.spec && !node.spec->find_input(port)) {
        error(it->first, "node " + quote(node.id) + " (" + node.spec->type() + ") has no input " + quote(port) +
                             suggestion(port, input_names) + " (inputs: " + list_names(input_names) + ")");
        continue;
      }
      PendingEdge pending;
      pending.edge.to_node = node.id;
      pending.edge.to_port = port;
      pending.edge.where = where(it->first);
      // Assigning to a YAML::Node that refers to a document node rewrites that
      // node (yaml-cpp's reference semantics), so `ref = ref["from"]` turned a
      // long-form edge shared through an alias into its plain `from` scalar:
      // the second user lost `feedback: true`. Only construct, never assign.
      const YAML::Node entry = it->second;
      if (entry.IsMap()) {
        const YAML::Node& ref = entry;
        check_duplicate_keys(ref, "input " + quote(node.id + "." + port) + ": key ");
        for (auto k = ref.begin(); k != ref.end(); ++k) {
          const std::string key = k->first.Scalar();
          if (std::find(kEdgeKeys.begin(), kEdgeKeys.end(), key) == kEdgeKeys.end())
            error(k->first, "input " + quote(node.id + "." + port) + ": unknown key " + quote(key) +
                                suggestion(key, kEdgeKeys) + " (allowed: " + list_names(kEdgeKeys) + ")");
        }
        if (ref["feedback"]) {
          const auto& f = ref["feedback"];
          if (!f.IsScalar() || (f.Scalar() != "true" && f.Scalar() != "false")) {
            error(value_location(key_node(ref, "feedback"), f),
                  "input " + quote(node.id + "." + port) + ": 'feedback' must be true or false");
          } else {
            pending.edge.feedback = f.Scalar() == "true";
          }
        }
        if (ref["seed"]) {
          pending.seed = ref["seed"];
          pending.has_seed = true;
          pending.seed_where = value_location(key_node(ref, "seed"), pending.seed);
        }
        if (!ref["from"]) {
          error(ref, "input " + quote(node.id + "." + port) + " has no 'from: NODE.PORT'");
          continue;
        }
      }
      const YAML::Node ref = entry.IsMap() ? entry["from"] : entry;
      if (!ref.IsScalar()) {
        error(value_location(it->first, ref),
              "input " + quote(node.id + "." + port) + " must name an output as NODE.PORT, not " + yaml_kind(ref));
        continue;
      }
      const std::string text = ref.Scalar();
      const auto dot = text.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
        error(ref, "input " + quote(node.id + "." + port) + ": " + quote(text) +
                       " is not an output reference; write NODE.PORT (e.g. read.image)");
        continue;
      }
      pending.edge.from_node = text.substr(0, dot);
      pending.edge.from_port = text.substr(dot + 1);
      pending.from_where = where(ref);
      pending_.push_back(std::move(pending));
    }
  }

  void resolve_edges() {
    std::map<std::string, const NodeDefinition*> by_id;  // find_node is a linear scan
    for (const auto& n : graph_.nodes) by_id.emplace(n.id, &n);
    auto find = [&](const std::string& id) -> const NodeDefinition* {
      auto it = by_id.find(id);
      return it == by_id.end() ? nullptr : it->second;
    };
    for (auto& p : pending_) {
      EdgeDefinition& e = p.edge;
      const NodeDefinition* producer = find(e.from_node);
      const NodeDefinition* consumer = find(e.to_node);
      if (!producer) {
        error(p.from_where, "input " + quote(e.to_node + "." + e.to_port) + " reads from unknown node " +
                                quote(e.from_node) + suggestion(e.from_node, known_ids_));
        continue;
      }
      if (!producer->spec || !consumer || !consumer->spec) continue;  // already reported
      const PortSpec* out = producer->spec->find_output(e.from_port);
      if (!out) {
        std::vector<std::string> outs;
        for (const auto& o : producer->spec->outputs()) outs.push_back(o.name);
        error(p.from_where, "node " + quote(e.from_node) + " (" + producer->spec->type() + ") has no output " +
                                quote(e.from_port) + suggestion(e.from_port, outs) + " (outputs: " + list_names(outs) +
                                ")");
        continue;
      }
      const PortSpec* in = consumer->spec->find_input(e.to_port);
      if (out->type != in->type && out->type != kAnyType && in->type != kAnyType) {
        error(p.from_where, "type mismatch: " + e.from_node + "." + e.from_port + " is '" + out->type + "' but " +
                                e.to_node + "." + e.to_port + " expects '" + in->type + "'");
        continue;
      }
      if (e.feedback) {
        if (!p.has_seed) {
          error(e.where, "feedback edge " + e.from_node + "." + e.from_port + " -> " + e.to_node + "." + e.to_port +
                             " has no 'seed:' (the value " + e.to_node + " reads at tick 0)");
          continue;
        }
        const std::string& type = in->type == kAnyType ? out->type : in->type;
        const TypeInfo* info = registry_.find_type(type);
        if (!info || !info->from_yaml) {
          error(p.seed_where, "feedback edge into " + e.to_node + "." + e.to_port + ": type '" + type +
                            "' has no YAML form for a seed");
          continue;
        }
        try {
          e.seed = info->from_yaml(p.seed);
        } catch (const YAML::Exception& ex) {
          error(p.seed_where, "feedback seed for " + e.to_node + "." + e.to_port + " is not a valid '" + type +
                            "': " + ex.msg);
          continue;
        } catch (const std::exception& ex) {
          error(p.seed_where, "feedback seed for " + e.to_node + "." + e.to_port + " is not a valid '" + type +
                            "': " + ex.what());
          continue;
        }
      } else if (p.has_seed) {
        error(p.seed_where, "input " + quote(e.to_node + "." + e.to_port) + " has a 'seed:' but is not a feedback edge "
                                                                        "(add 'feedback: true')");
        continue;
      }
      graph_.edges.push_back(e);
    }
  }

  void check_required_inputs() {
    std::set<std::pair<std::string, std::string>> connected_inputs;  // (node, port): no N x E scan
    for (const auto& p : pending_) connected_inputs.emplace(p.edge.to_node, p.edge.to_port);
    for (const auto& node : graph_.nodes) {
      if (!node.spec) continue;
      for (const auto& in : node.spec->inputs()) {
        if (in.optional) continue;
        const bool connected = connected_inputs.count({node.id, in.name}) > 0;
        if (!connected)
          error(node_keys_[node.id], "node " + quote(node.id) + " (" + node.spec->type() + "): required input " +
                                         quote(in.name) + " (" + in.type + ") is not connected",
                {in.doc.empty() ? "connect it under 'inputs:' as " + in.name + ": NODE.PORT"
                                : in.name + ": " + in.doc});
      }
    }
  }

  // A cycle of ordinary edges has no tick to start from; show its ports, as
  // Drake does for algebraic loops.
  void check_cycles() {
    std::map<std::string, std::vector<const EdgeDefinition*>> out_edges;
    for (const auto& e : graph_.edges)
      if (!e.feedback) out_edges[e.from_node].push_back(&e);
    std::map<std::string, int> state;  // 0 new, 1 on the path, 2 done
    std::set<std::string> reported;
    // Depth-first with an explicit stack: a recursive walk overflowed the
    // stack on a chain of 20000 nodes.
    struct Frame {
      const std::string* id;
      std::size_t next = 0;
    };
    std::vector<const EdgeDefinition*> path;  // the edges from the walk's root to the top frame
    for (const auto& n : graph_.nodes) {
      if (state[n.id] != 0) continue;
      state[n.id] = 1;
      std::vector<Frame> frames{Frame{&n.id}};
      while (!frames.empty()) {
        const std::string& id = *frames.back().id;
        const auto& edges = out_edges[id];
        if (frames.back().next == edges.size()) {
          state[id] = 2;
          frames.pop_back();
          if (!frames.empty()) path.pop_back();
          continue;
        }
        const EdgeDefinition* e = edges[frames.back().next++];
        int& next_state = state[e->to_node];
        if (next_state == 1) {
          auto start = std::find_if(path.begin(), path.end(),
                                    [&](const EdgeDefinition* p) { return p->from_node == e->to_node; });
          std::vector<const EdgeDefinition*> cycle(start, path.end());
          cycle.push_back(e);
          std::string chain, key;
          for (const auto* c : cycle) {
            chain += (chain.empty() ? "" : ", ") + c->from_node + "." + c->from_port + " -> " + c->to_node + "." +
                     c->to_port;
            key += c->to_node + ",";
          }
          if (reported.insert(key).second)
            error(cycle.back()->where, "cycle without a feedback edge: " + chain,
                  {"mark one edge of the loop `feedback: true` with a `seed:` to carry tick t to tick t+1"});
        } else if (next_state == 0) {
          next_state = 1;
          path.push_back(e);
          frames.push_back(Frame{&e->to_node});
        }
      }
    }
  }

  Registry& registry_;
  const LoadOptions& options_;
  std::string file_;
  std::filesystem::path base_;
  std::set<std::string> nodes_with_param_errors_;
  std::vector<Diagnostic> diagnostics_;
  GraphDefinition graph_;
  YAML::Node root_;
  std::vector<std::string> known_ids_;
  std::map<std::string, YAML::Node> node_keys_;
  std::vector<PendingEdge> pending_;
  const std::string* text_ = nullptr;  // the YAML text, for character columns
  std::vector<std::size_t> line_starts_;
};

}  // namespace

LoadResult load_graph_text(const std::string& yaml, const std::string& file_name, Registry& registry,
                           const LoadOptions& options, const std::filesystem::path& base_directory) {
  Loader loader(registry, options, file_name, base_directory);
  LoadResult result = loader.load(yaml);
  if (result.graph) result.graph->file = base_directory / std::filesystem::path(file_name).filename();
  return result;
}

LoadResult load_graph_file(const std::filesystem::path& file, Registry& registry, const LoadOptions& options) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(file, ec)) {
    LoadResult r;
    r.diagnostics.push_back(Diagnostic{SourceLocation{file.string(), 1, 1},
                                       std::filesystem::exists(file, ec) ? "cannot read the graph file"
                                                                     : "graph file does not exist",
                                       {}});
    return r;
  }
  std::stringstream text;
  text << in.rdbuf();
  auto base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  LoadResult result = load_graph_text(text.str(), file.string(), registry, options, base);
  if (result.graph) result.graph->file = file;
  return result;
}

GraphDefinition load_graph_or_throw(const std::filesystem::path& file, Registry& registry, const LoadOptions& options) {
  LoadResult r = load_graph_file(file, registry, options);
  if (!r.ok()) throw ConfigError(std::move(r.diagnostics));
  return std::move(*r.graph);
}

}  // namespace visatec
