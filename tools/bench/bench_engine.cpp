// Engine overhead and parallelism, each beside its baseline in the same run:
//   BM_EngineChain/10 vs BM_TbbChain/10: ten trivial serial nodes in a chain,
//     through the engine and hand-written on the oneTBB flow graph (per message).
//   BM_PythonChain/10 beside BM_EngineChain/10: the same chain of ten trivial
//     nodes written in Python (bench_python_nodes.py; the interpreter starts
//     in-process): the difference per message / 10 is the cost of a Python hop.
//   BM_TwoBranches/1 vs /2: two independent CPU-heavy branches on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <chrono>

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"

namespace {

using namespace visatec;

constexpr int kMessages = 20000;
constexpr int kThreads = 2;
constexpr int kInFlight = 2 * kThreads;

struct CountOptions {
  std::int64_t count = 10;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("count", &CountOptions::count, "how many values").minimum(1);
  }
};

class CountNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", "the tick number"};
  static NodeSpec spec() {
    return NodeSpec("bench.Count", "0, 1, 2, ... up to count").ports(kValue).options<CountOptions>();
  }
  void open(const OpenContext& c) override { count_ = c.options<CountOptions>().count; }
  void process(ProcessContext& c) override {
    kValue.send(c, double(c.tick()));
    if (c.tick() + 1 >= count_) c.end_of_stream();
  }

 private:
  std::int64_t count_ = 0;
};

class IncrementNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kIncremented{"value", "value + 1"};
  static NodeSpec spec() { return NodeSpec("bench.Increment", "value + 1").ports(kValue, kIncremented); }
  void process(ProcessContext& c) override { kIncremented.send(c, kValue(c) + 1.0); }
};

// Deterministic CPU work: a fixed number of floating-point steps.
double burn(double x, int steps) {
  for (int i = 0; i < steps; ++i) x = x * 1.0000001 + 1e-7;
  return x;
}

struct BurnOptions {
  int steps = 1000000;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("steps", &BurnOptions::steps, "floating-point steps per value").minimum(0);
  }
};

class BurnNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kBurnt{"value", "the number after the work"};
  static NodeSpec spec() {
    return NodeSpec("bench.Burn", "fixed CPU work").ports(kValue, kBurnt).options<BurnOptions>();
  }
  void open(const OpenContext& c) override { steps_ = c.options<BurnOptions>().steps; }
  void process(ProcessContext& c) override { kBurnt.send(c, burn(kValue(c), steps_)); }

 private:
  int steps_ = 0;
};

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    reg->add<CountNode>();
    reg->add<IncrementNode>();
    reg->add<BurnNode>();
    return reg;
  }();
  return *r;
}

// `python`: the hops are py.Increment nodes of bench_python_nodes.py.
GraphDefinition chain_graph(int length, int messages, bool python = false) {
  std::string yaml = python ? "python: [bench_python_nodes.py]\n" : "";
  yaml += "nodes:\n  source: {type: bench.Count, params: {count: " + std::to_string(messages) + "}}\n";
  std::string previous = "source";
  for (int i = 0; i < length; ++i) {
    const std::string id = "n" + std::to_string(i);
    yaml += "  " + id + ": {type: " + (python ? "py.Increment" : "bench.Increment") + ", inputs: {value: " +
            previous + ".value}}\n";
    previous = id;
  }
  LoadResult r = load_graph_text(yaml, "chain.yaml", registry(), {}, VISATEC_BENCH_DIR);
  if (!r.ok()) throw std::runtime_error(format_diagnostics(r.diagnostics));
  return std::move(*r.graph);
}

void run_chain(benchmark::State& state, bool python) {
  const GraphDefinition graph = chain_graph(int(state.range(0)), kMessages, python);
  RunOptions options;
  options.threads = kThreads;
  options.max_in_flight = kInFlight;
  for (auto _ : state) {
    RunReport report = run_graph(graph, options);
    if (!report.ok || report.ticks != kMessages) state.SkipWithError("engine run failed");
  }
  state.SetItemsProcessed(state.iterations() * kMessages);
  state.counters["us_per_message"] =
      benchmark::Counter(double(kMessages), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_EngineChain(benchmark::State& state) { run_chain(state, false); }
BENCHMARK(BM_EngineChain)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_PythonChain(benchmark::State& state) { run_chain(state, true); }
BENCHMARK(BM_PythonChain)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same chain written directly on the flow graph: a source, a limiter for
// the same in-flight bound, ten serial function nodes passing a shared value.
void BM_TbbChain(benchmark::State& state) {
  const int length = int(state.range(0));
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, kThreads);
  tbb::task_arena arena(kThreads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::flow::graph g;
      int next = 0;
      using Message = std::shared_ptr<const double>;
      tbb::flow::input_node<Message> source(g, [&](tbb::flow_control& control) -> Message {
        if (next >= kMessages) {
          control.stop();
          return {};
        }
        return std::make_shared<const double>(double(next++));
      });
      tbb::flow::limiter_node<Message> limiter(g, kInFlight);
      std::vector<std::unique_ptr<tbb::flow::function_node<Message, Message>>> chain;
      for (int i = 0; i < length; ++i)
        chain.push_back(std::make_unique<tbb::flow::function_node<Message, Message>>(
            g, tbb::flow::serial, [](const Message& m) { return std::make_shared<const double>(*m + 1.0); }));
      tbb::flow::function_node<Message> sink(g, tbb::flow::serial, [&](const Message& m) {
        benchmark::DoNotOptimize(*m);
        limiter.decrementer().try_put(tbb::flow::continue_msg());
      });
      tbb::flow::make_edge(source, limiter);
      tbb::flow::make_edge(limiter, *chain.front());
      for (int i = 0; i + 1 < length; ++i) tbb::flow::make_edge(*chain[i], *chain[i + 1]);
      tbb::flow::make_edge(*chain.back(), sink);
      source.activate();
      g.wait_for_all();
    });
  }
  state.SetItemsProcessed(state.iterations() * kMessages);
  state.counters["us_per_message"] =
      benchmark::Counter(double(kMessages), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TbbChain)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

// Two independent heavy branches; the argument is the thread count.
void BM_TwoBranches(benchmark::State& state) {
  const std::string yaml = R"(
nodes:
  source: {type: bench.Count, params: {count: 16}}
  left: {type: bench.Burn, params: {steps: 2000000}, inputs: {value: source.value}}
  right: {type: bench.Burn, params: {steps: 2000000}, inputs: {value: source.value}}
)";
  LoadResult r = load_graph_text(yaml, "branches.yaml", registry());
  RunOptions options;
  options.threads = int(state.range(0));
  for (auto _ : state) {
    RunReport report = run_graph(*r.graph, options);
    if (!report.ok) state.SkipWithError("engine run failed");
  }
}
BENCHMARK(BM_TwoBranches)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
