// visatec run | validate | graph
#include <csignal>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "registry_setup.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"

namespace visatec::cli {

namespace {

// Set by SIGINT or SIGTERM; the tick generator polls it, so a stopped run
// still closes its nodes (CSV, plots) and writes its trace.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_stop_signal{0};

extern "C" void on_interrupt(int signal_number) {
  if (g_interrupted.exchange(true)) std::_Exit(128 + signal_number);  // a second one: leave at once
  g_stop_signal.store(signal_number);
}

struct GraphArguments {
  std::string file;
  std::vector<std::string> sets;
  std::vector<std::string> plugins;
};

void add_graph_arguments(CLI::App* command, GraphArguments& args) {
  command->add_option("graph", args.file, "the graph file (YAML)")->required();
  command->add_option("--set", args.sets, "NAME=VALUE sets a graph parameter, NODE.PARAM=VALUE a node parameter")
      ->take_all();
  command->add_option("--plugin", args.plugins, "load a plugin library (repeatable)")->take_all();
}

// Loads and checks; prints every diagnostic. Empty optional on failure.
// `structure_only`: GraphBuilder::structure_only, for `graph`.
// `quiet`: print nothing (a first look whose errors the full load reports).
std::optional<GraphDefinition> load(Registry& registry, const GraphArguments& args, bool structure_only = false,
                                    bool quiet = false) {
  if (!setup_registry(registry, {})) return std::nullopt;
  LoadOptions options;
  options.structure_only = structure_only;
  options.overrides = args.sets;
  for (const auto& p : args.plugins) options.plugins.emplace_back(p);
  LoadResult result = load_graph_file(args.file, registry, options);
  if (!result.ok()) {
    if (quiet) return std::nullopt;
    std::cerr << format_diagnostics(result.diagnostics);
    std::cerr << result.diagnostics.size() << (result.diagnostics.size() == 1 ? " error" : " errors") << " in "
              << args.file << "\n";
    return std::nullopt;
  }
  return std::move(result.graph);
}

// A quoted dot ID: quotes and backslashes in a graph name must not end it.
std::string dot_id(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

// A graph's prepare steps that have to run, with the arguments to run them
// with and where the graph names them. None when its structure has errors: the
// full load then reports them all.
constexpr int kMaxPrepareDepth = 8;

struct PendingStep {
  GraphArguments arguments;
  SourceLocation where;
};

std::vector<PendingStep> pending_prepare_steps(const GraphArguments& args) {
  Registry registry;
  auto graph = load(registry, args, /*structure_only=*/true, /*quiet=*/true);
  std::vector<PendingStep> steps;
  if (!graph) return steps;
  for (const PrepareStep& step : graph->prepare())
    if (step.pending()) steps.push_back({{step.graph.string(), step.overrides, args.plugins}, step.where});
  return steps;
}

// visatec run: the pending prepare steps first, each a run of its own, then the graph.
int run_file(const GraphArguments& args, const RunOptions& cli_options, const std::string& trace_file, int depth) {
  if (depth > kMaxPrepareDepth) {
    std::cerr << "visatec: error: " << args.file << ": prepare steps nest deeper than " << kMaxPrepareDepth
              << " (a graph that prepares itself?)\n";
    return 2;
  }
  for (const PendingStep& step : pending_prepare_steps(args)) {
    spdlog::info("{}: preparing with {}", args.file, step.arguments.file);
    RunOptions step_options;
    step_options.threads = cli_options.threads;
    if (const int code = run_file(step.arguments, step_options, "", depth + 1); code != 0) {
      std::cerr << to_string(step.where) << ": error: the prepare step " << step.arguments.file << " failed\n";
      return code;
    }
  }

  Registry registry;
  auto graph = load(registry, args);
  if (!graph) return 2;
  RunOptions options = merge_run_settings(*graph, cli_options);
  options.trace_file = trace_file;
  options.interrupt = &g_interrupted;
  g_interrupted.store(false);
  g_stop_signal.store(0);
  auto previous_interrupt = std::signal(SIGINT, on_interrupt);
  auto previous_terminate = std::signal(SIGTERM, on_interrupt);
  const auto restore = [&] {
    std::signal(SIGINT, previous_interrupt);
    std::signal(SIGTERM, previous_terminate);
  };
  RunReport report;
  try {
    report = run_graph(*graph, options);
  } catch (const std::exception& e) {
    restore();
    std::cerr << "visatec: error: " << e.what() << "\n";
    return 1;
  }
  restore();
  if (!report.ok) {
    std::cerr << "visatec: error: " << report.error << "\n";
    if (!trace_file.empty()) std::cerr << "trace written to " << trace_file << "\n";
    return 1;
  }
  spdlog::info("{}: {} ticks in {:.3f} s{}", graph->name().empty() ? args.file : graph->name(), report.ticks,
               report.wall_seconds, report.interrupted ? " (interrupted)" : "");
  if (!trace_file.empty()) spdlog::info("trace written to {}", trace_file);
  return report.interrupted ? 128 + (g_stop_signal.load() ? g_stop_signal.load() : SIGINT) : 0;
}

// visatec validate: the prepare graphs completely; the graph itself completely
// once its prepare steps have made their files, before that its structure (its
// options may name what they will make).
int validate_file(const GraphArguments& args, int depth) {
  if (depth > kMaxPrepareDepth) {
    std::cerr << args.file << ": error: prepare steps nest deeper than " << kMaxPrepareDepth << "\n";
    return 2;
  }
  const std::vector<PendingStep> steps = pending_prepare_steps(args);
  for (const PendingStep& step : steps)
    if (const int code = validate_file(step.arguments, depth + 1); code != 0) return code;
  Registry registry;
  auto graph = load(registry, args, /*structure_only=*/!steps.empty());
  if (!graph) return 2;
  std::cout << args.file << ": ok (" << graph->nodes().size() << " nodes, " << graph->edges().size() << " edges)";
  if (!steps.empty())
    std::cout << "; its structure only: its options are checked once the prepare step" << (steps.size() > 1 ? "s have" : " has")
              << " run (visatec run does that first)";
  std::cout << "\n";
  return 0;
}

}  // namespace

void add_graph_commands(CLI::App& app, CommandResult& result) {
  // ---- run ---------------------------------------------------------------------
  auto run_args = std::make_shared<GraphArguments>();
  auto run_options = std::make_shared<RunOptions>();
  auto trace_file = std::make_shared<std::string>();
  auto log_level = std::make_shared<std::string>("info");
  CLI::App* run = app.add_subcommand("run", "check a graph, then run it");
  add_graph_arguments(run, *run_args);
  run->add_option("--threads", run_options->threads, "worker threads (default: all cores; 1 = one core)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--max-in-flight", run_options->max_in_flight, "ticks in flight at most (default 2 x threads)")
      ->check(CLI::Range(1, 1 << 20));
  run->add_option("--max-ticks", run_options->max_ticks, "stop after this many ticks")->check(CLI::NonNegativeNumber);
  run->add_option("--trace", *trace_file, "write a Chrome trace-event JSON file (opens in Perfetto)");
  run->add_option("--log-level", *log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  run->callback([&result, run_args, run_options, trace_file, log_level] {
    spdlog::set_level(spdlog::level::from_str(*log_level));
    result.exit_code = run_file(*run_args, *run_options, *trace_file, 0);
  });

  // ---- validate ----------------------------------------------------------------
  auto validate_args = std::make_shared<GraphArguments>();
  CLI::App* validate = app.add_subcommand("validate", "check a graph completely without running it");
  add_graph_arguments(validate, *validate_args);
  validate->callback([&result, validate_args] { result.exit_code = validate_file(*validate_args, 0); });

  // ---- graph -------------------------------------------------------------------
  auto graph_args = std::make_shared<GraphArguments>();
  auto format = std::make_shared<std::string>("dot");
  CLI::App* graph_command = app.add_subcommand("graph", "print a graph as Graphviz dot or Mermaid (its structure is checked; `validate` checks everything `run` would)");
  add_graph_arguments(graph_command, *graph_args);
  graph_command->add_option("--format", *format, "dot or mermaid")->check(CLI::IsMember({"dot", "mermaid"}));
  graph_command->callback([&result, graph_args, format] {
    Registry registry;
    auto graph = load(registry, *graph_args, /*structure_only=*/true);
    if (!graph) {
      result.exit_code = 2;
      return;
    }
    if (*format == "dot") {
      std::cout << "digraph " << dot_id(graph->name().empty() ? "graph" : graph->name()) << " {\n  rankdir=LR;\n"
                << "  node [shape=record, fontname=\"Helvetica\"];\n";
      for (const auto& n : graph->nodes())
        std::cout << "  " << dot_id(n.id) << " [label=\"" << n.id << "\\n" << n.type() << "\"];\n";
      for (const auto& e : graph->edges())
        std::cout << "  " << dot_id(graph->node(e.from.node).id) << " -> " << dot_id(graph->node(e.to.node).id)
                  << " [label=\"" << graph->output(e.from).name << " → " << graph->input(e.to).name << "\""
                  << (e.feedback ? ", style=dashed, constraint=false" : "") << "];\n";
      std::cout << "}\n";
    } else {
      std::cout << "flowchart LR\n";
      for (const auto& n : graph->nodes()) std::cout << "  " << n.id << "[\"" << n.id << "<br/>" << n.type() << "\"]\n";
      for (const auto& e : graph->edges())
        std::cout << "  " << graph->node(e.from.node).id << (e.feedback ? " -. " : " -- ") << "\""
                  << graph->output(e.from).name << " → " << graph->input(e.to).name << "\""
                  << (e.feedback ? " .-> " : " --> ") << graph->node(e.to.node).id << "\n";
    }
  });
}

}  // namespace visatec::cli
