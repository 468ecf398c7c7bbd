// The YAML front end: reads a graph file, checks its YAML structure (keys,
// maps, run settings), records where everything was written and hands nodes,
// parameters and edges (node_reading.cpp) to the GraphBuilder, which checks
// them.
#include "visatec/engine/graph_loader.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "graph_substitution.hpp"
#include "names.hpp"
#include "node_reading.hpp"
#include "numbers.hpp"
#include "plugin_loading.hpp"
#include "yaml_reading.hpp"

namespace visatec {

namespace {

using namespace detail;

const std::vector<std::string> kTopLevelKeys{"graph", "description", "params", "prepare", "plugins", "python", "nodes", "run"};
const std::vector<std::string> kPrepareKeys{"graph", "unless_exists", "set"};
const std::vector<std::string> kRunKeys{"max_ticks", "threads", "max_in_flight"};
// Bounds for the run settings: beyond them `2 x threads` and the in-flight
// limit would overflow an int, and nobody has a million cores.
constexpr std::int64_t kMaxThreads = 1024;
constexpr std::int64_t kMaxInFlight = 1 << 20;

bool allowed(const std::vector<std::string>& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

class Loader {
 public:
  Loader(Registry& registry, const LoadOptions& options, const std::string& text, std::string file_name,
         std::filesystem::path base)
      : registry_(registry), options_(options), doc_(std::move(file_name), text), params_(doc_), builder_(registry),
        nodes_(doc_, params_, registry, builder_), base_(std::move(base)) {}

  BuildResult load(const std::filesystem::path& graph_file) {
    try {
      read();
    } catch (const YAML::Exception& e) {
      // A conversion this loader does not guard: still a diagnostic, never a crash.
      error(doc_.where(e.mark), "cannot read this value: " + e.msg);
    } catch (const std::exception& e) {
      error(doc_.top(), std::string("cannot load the graph: ") + e.what());
    }
    builder_.file(graph_file).directory(base_).structure_only(options_.structure_only);
    for (const auto& [name, value] : params_.values()) builder_.graph_param(name, value);
    return builder_.build();
  }

 private:
  void error(SourceLocation at, std::string message, std::vector<std::string> notes = {}) {
    builder_.report(Diagnostic{std::move(at), std::move(message), std::move(notes)});
  }
  void error(const YAML::Node& n, std::string message) { error(doc_.where(n), std::move(message)); }
  Report reporter() {
    return [this](Diagnostic d) { builder_.report(std::move(d)); };
  }
  void report_duplicates(const YAML::Node& map, const std::string& what) {
    for (auto& d : doc_.duplicate_keys(map, what)) builder_.report(std::move(d));
  }
  // Where an override from the command line is reported: the graph's `params:`
  // section if it has one, else the top of the file.
  SourceLocation command_line_location() const { return root_["params"] ? doc_.where(root_["params"]) : doc_.top(); }

  void read() {
    Diagnostic syntax;
    const std::optional<YAML::Node> root = doc_.parse(syntax);
    if (!root) {
      builder_.report(std::move(syntax));
      return;
    }
    if (!root->IsMap()) {
      error(*root, root->IsNull() ? "the graph file is empty: expected a map with a 'nodes:' section"
                                  : std::string("the graph file must be a map with a 'nodes:' section, not ") +
                                        yaml_kind(*root));
      return;
    }
    root_ = *root;
    report_duplicates(root_, "top-level key ");
    for (auto it = root_.begin(); it != root_.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed(kTopLevelKeys, key))
        error(it->first, "unknown top-level key " + quote(key) + suggestion(key, kTopLevelKeys) + " (allowed: " +
                             list_names(kTopLevelKeys) + ")");
    }
    if (root_["graph"]) builder_.name(scalar_or_error("graph", "'graph' (the graph's name)"));
    if (root_["description"]) builder_.description(scalar_or_error("description", "'description'"));
    params_.read(root_["params"], key_node(root_, "params"), reporter());
    params_.apply_overrides(options_.overrides, command_line_location(), reporter());
    for (auto& plugin : load_plugins(doc_, root_, options_.plugins, params_, base_, registry_, reporter()))
      builder_.plugin(std::move(plugin));
    load_python_files(doc_, root_, params_, base_, registry_, reporter());
    read_prepare(root_["prepare"]);
    read_run(root_["run"]);
    nodes_.read(root_);
    apply_node_overrides();
  }

  std::string scalar_or_error(const std::string& key, const std::string& what) {
    const YAML::Node n = root_[key];
    if (!n.IsScalar()) {
      error(doc_.value_location(key_node(root_, key), n), what + " must be a scalar, not " + yaml_kind(n));
      return {};
    }
    return n.Scalar();
  }

  void read_run(const YAML::Node& run) {
    if (!run) return;
    if (!run.IsMap()) {
      error(doc_.value_location(key_node(root_, "run"), run),
            std::string("'run' must be a map (max_ticks, threads, max_in_flight), not ") + yaml_kind(run));
      return;
    }
    report_duplicates(run, "run setting ");
    GraphRunSettings settings;
    for (auto it = run.begin(); it != run.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed(kRunKeys, key)) {
        error(it->first, "unknown run setting " + quote(key) + suggestion(key, kRunKeys) + " (allowed: " +
                             list_names(kRunKeys) + ")");
        continue;
      }
      const YAML::Node v = it->second;  // a copy: it-> is a proxy that ends with the statement
      const auto at = doc_.value_location(it->first, v);
      const std::optional<std::int64_t> parsed = v.IsScalar() ? parse_int(v.Scalar()) : std::nullopt;
      if (!parsed) {
        error(at, "run setting " + quote(key) + " must be a whole number" +
                      (v.IsScalar() && looks_like_int(v.Scalar()) ? " that fits 64 bits" : ""));
        continue;
      }
      const std::int64_t n = *parsed;
      const std::int64_t minimum = key == "max_ticks" ? 0 : 1;
      const std::int64_t maximum = key == "threads"        ? kMaxThreads
                                   : key == "max_in_flight" ? kMaxInFlight
                                                            : std::numeric_limits<std::int64_t>::max();
      if (n < minimum || n > maximum) {
        error(at, "run setting " + quote(key) + " must be " +
                      (n < minimum ? "at least " + std::to_string(minimum) : "at most " + std::to_string(maximum)));
        continue;
      }
      if (key == "max_ticks") settings.max_ticks = n;
      if (key == "threads") settings.threads = int(n);
      if (key == "max_in_flight") settings.max_in_flight = int(n);
    }
    builder_.run_settings(settings);
  }

  // A scalar with ${name} substituted, as text; nullopt when that failed (reported).
  std::optional<std::string> text_of(const YAML::Node& scalar) {
    bool substituted = false;
    bool failed = false;
    const Report report = [&](Diagnostic d) {
      failed = true;
      builder_.report(std::move(d));
    };
    const std::optional<ParamValue> value = params_.substitute(scalar, substituted, report);
    if (failed) return std::nullopt;
    if (!substituted) return scalar.Scalar();
    if (!value) return std::nullopt;
    if (const auto* text = std::get_if<std::string>(&*value)) return *text;
    return format_param(*value);
  }

  // `prepare:` a list of {graph, unless_exists, set}: graphs the CLI runs first.
  void read_prepare(const YAML::Node& prepare) {
    if (!prepare) return;
    if (!prepare.IsSequence()) {
      error(doc_.value_location(key_node(root_, "prepare"), prepare),
            std::string("'prepare' must be a list of steps ({graph, unless_exists, set}), not ") + yaml_kind(prepare));
      return;
    }
    for (const YAML::Node& item : prepare) {
      if (!item.IsMap()) {
        error(item, std::string("a prepare step must be a map (graph, unless_exists, set), not ") + yaml_kind(item));
        continue;
      }
      report_duplicates(item, "prepare key ");
      PrepareStep step;
      step.where = doc_.where(item);
      bool ok = true;
      for (auto it = item.begin(); it != item.end(); ++it) {
        const std::string key = it->first.Scalar();
        if (!allowed(kPrepareKeys, key)) {
          error(it->first, "unknown prepare key " + quote(key) + suggestion(key, kPrepareKeys) + " (allowed: " +
                               list_names(kPrepareKeys) + ")");
          ok = false;
        }
      }
      const YAML::Node graph = item["graph"];
      if (!graph || !graph.IsScalar() || graph.Scalar().empty()) {
        error(graph ? graph : item, "a prepare step needs 'graph': the graph file to run first");
        continue;
      }
      const auto resolve = [this](const std::string& path) {
        const std::filesystem::path p(path);
        return p.is_absolute() ? p : base_ / p;
      };
      if (auto text = text_of(graph)) {
        step.graph = resolve(*text);
        std::error_code missing;
        if (!std::filesystem::is_regular_file(step.graph, missing)) {
          error(graph, "prepare graph " + quote(step.graph.string()) + " does not exist");
          ok = false;
        }
      } else {
        ok = false;
      }
      if (const YAML::Node unless = item["unless_exists"]) {
        if (!unless.IsScalar()) {
          error(unless, std::string("'unless_exists' must be a file path, not ") + yaml_kind(unless));
          ok = false;
        } else if (auto text = text_of(unless)) {
          step.unless_exists = resolve(*text);
        } else {
          ok = false;
        }
      }
      if (const YAML::Node set = item["set"]) {
        if (!set.IsMap()) {
          error(set, std::string("'set' must be a map of the prepare graph's parameters, not ") + yaml_kind(set));
          ok = false;
        } else {
          for (auto it = set.begin(); it != set.end(); ++it) {
            const YAML::Node v = it->second;  // a copy: it-> is a proxy that ends with the statement
            if (!v.IsScalar()) {
              error(v, "prepare parameter " + quote(it->first.Scalar()) + " must be a scalar");
              ok = false;
              continue;
            }
            if (auto text = text_of(v)) step.overrides.push_back(it->first.Scalar() + "=" + *text);
            else ok = false;
          }
        }
      }
      if (ok) builder_.prepare(std::move(step));
    }
  }

  // --set NODE.PARAM=VALUE: read like the node's own parameters, checked by
  // the builder after them, reported on the command line.
  void apply_node_overrides() {
    const SourceLocation at = command_line_location();
    for (const auto& text : options_.overrides) {
      std::string name, value;
      if (!split_override(text, name, value)) continue;
      const auto dot = name.find('.');
      if (dot == std::string::npos) continue;
      const std::string node = name.substr(0, dot), param = name.substr(dot + 1);
      const std::string label = "--set " + quote(name);
      const NodeSpec* spec = nodes_.spec_of(node);
      const ParamSpec* declared = spec ? spec->find_param(param) : nullptr;
      std::vector<Diagnostic> problems;
      const Report report = [&](Diagnostic d) {
        d.where = at;
        d.message = label + ": " + d.message;
        problems.push_back(std::move(d));
      };
      auto input = params_.node_param(override_node(value), at, declared, report);
      if (!input) {
        builder_.refused_override(node, param, std::move(problems));
        continue;
      }
      if (auto* literal = std::get_if<Literal>(&*input)) builder_.override_param(node, param, std::move(*literal), label, at);
      else builder_.override_param(node, param, std::get<ParamValue>(std::move(*input)), label, at);
    }
  }

  Registry& registry_;
  const LoadOptions& options_;
  YamlDocument doc_;
  GraphParameters params_;
  GraphBuilder builder_;
  NodeReader nodes_;
  std::filesystem::path base_;
  YAML::Node root_;
};

}  // namespace

LoadResult load_graph_text(const std::string& yaml, const std::string& file_name, Registry& registry,
                           const LoadOptions& options, const std::filesystem::path& base_directory) {
  return Loader(registry, options, yaml, file_name, base_directory)
      .load(base_directory / std::filesystem::path(file_name).filename());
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
  const std::string yaml = text.str();
  auto base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return Loader(registry, options, yaml, file.string(), base).load(file);
}

GraphDefinition load_graph_or_throw(const std::filesystem::path& file, Registry& registry, const LoadOptions& options) {
  LoadResult r = load_graph_file(file, registry, options);
  if (!r.ok()) throw ConfigError(std::move(r.diagnostics));
  return std::move(*r.graph);
}

}  // namespace visatec
