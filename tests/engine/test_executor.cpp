// The scheduler: ordering, joins by tick, the in-flight limit, feedback edges,
// failures, end of stream, tracing.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/trace.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

using namespace visatec;

namespace {

// What the test sinks saw; tests run one at a time, so one log serves all.
struct Log {
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, double>> seen;
  std::atomic<int> in_flight{0};
  std::atomic<int> max_in_flight{0};
  std::atomic<int> closed{0};
  void reset() {
    std::lock_guard<std::mutex> lock(mutex);
    seen.clear();
    in_flight = 0;
    max_in_flight = 0;
    closed = 0;
  }
};
Log g_log;

struct RecordOptions {
  bool leave = false;
  int wait_for_in_flight = 0;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("leave", &RecordOptions::leave, "");
    s.field("wait_for_in_flight", &RecordOptions::wait_for_in_flight,
            "at the first tick, wait (up to 2 s) until this many ticks entered");
  }
};

class RecordNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", ""};
  static NodeSpec spec() {
    return NodeSpec("test.Record", "records (tick, value)").ports(kValue).options<RecordOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<RecordOptions>(); }
  void process(ProcessContext& c) override {
    // Holding the first tick here lets the source run ahead as far as the
    // limiter allows, whatever the machine's load: the bound is then reached
    // deterministically.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (c.tick() == 0 && g_log.in_flight.load() < options_.wait_for_in_flight &&
           std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(g_log.mutex);
    g_log.seen.emplace_back(c.tick(), kValue(c));
    if (options_.leave) g_log.in_flight -= 1;
  }
  void close() override { g_log.closed += 1; }

 private:
  RecordOptions options_;
};

struct EnterOptions {
  std::int64_t count = 50;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("count", &EnterOptions::count, "");
  }
};

// A source that counts the ticks between it and the sink.
class EnterNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", ""};
  static NodeSpec spec() { return NodeSpec("test.Enter", "source").ports(kValue).options<EnterOptions>(); }
  void open(const OpenContext& c) override { options_ = c.options<EnterOptions>(); }
  void process(ProcessContext& c) override {
    const int now = ++g_log.in_flight;
    int seen = g_log.max_in_flight.load();
    while (now > seen && !g_log.max_in_flight.compare_exchange_weak(seen, now)) {
    }
    kValue.send(c, double(c.tick()));
    if (c.tick() + 1 >= options_.count) c.end_of_stream();
  }
  void close() override { g_log.closed += 1; }

 private:
  EnterOptions options_;
};

// Concurrent, with a tick-dependent delay, so ticks finish out of order.
class ScrambleNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", ""};
  static constexpr Output<double> kSame{"value", ""};
  static NodeSpec spec() { return NodeSpec("test.Scramble", "delays odd ticks").ports(kValue, kSame).concurrent(); }
  void process(ProcessContext& c) override {
    if (c.tick() % 3 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(3));
    kSame.share(c, kValue.shared(c));
  }
};

struct Fixture {
  Registry registry;
  Fixture() {
    register_builtin_nodes(registry);
    registry.load_plugin(VISATEC_TEST_PLUGIN);
    registry.add<RecordNode>();
    registry.add<EnterNode>();
    registry.add<ScrambleNode>();
    g_log.reset();
  }
  GraphDefinition load(const std::string& yaml) {
    LoadResult r = load_graph_text(yaml, "test.yaml", registry);
    INFO(format_diagnostics(r.diagnostics));
    REQUIRE(r.ok());
    return std::move(*r.graph);
  }
};

}  // namespace

TEST_CASE_METHOD(Fixture, "a chain sees every tick once, in order, and the stream ends with the source") {
  auto g = load(R"(
nodes:
  count: {type: test.Counter, params: {count: 20}}
  add: {type: test.Add, params: {amount: 0.5}, inputs: {value: count.value}}
  record: {type: test.Record, inputs: {value: add.value}}
)");
  RunOptions options;
  options.threads = 2;
  RunReport report = run_graph(g, options);
  REQUIRE(report.ok);
  CHECK(report.ticks == 20);
  REQUIRE(g_log.seen.size() == 20);
  for (std::size_t i = 0; i < 20; ++i) {
    CHECK(g_log.seen[i].first == std::int64_t(i));
    CHECK(g_log.seen[i].second == Approx(double(i) + 0.5));
  }
  CHECK(g_log.closed == 1);
}

TEST_CASE_METHOD(Fixture, "a serial node behind a concurrent one still sees ticks in order") {
  auto g = load(R"(
nodes:
  count: {type: test.Counter, params: {count: 30}}
  scramble: {type: test.Scramble, inputs: {value: count.value}}
  record: {type: test.Record, inputs: {value: scramble.value}}
)");
  RunOptions options;
  options.threads = 2;
  options.max_in_flight = 6;
  REQUIRE(run_graph(g, options).ok);
  REQUIRE(g_log.seen.size() == 30);
  for (std::size_t i = 0; i < 30; ++i) CHECK(g_log.seen[i].first == std::int64_t(i));
}

TEST_CASE_METHOD(Fixture, "inputs are joined by tick across branches of different speed") {
  auto g = load(R"(
nodes:
  count: {type: test.Counter, params: {count: 25}}
  slow: {type: test.Scramble, inputs: {value: count.value}}
  fast: {type: test.Add, params: {amount: 1000}, inputs: {value: count.value}}
  sum: {type: test.Add, params: {amount: 0}, inputs: {value: slow.value, other: fast.value}}
  record: {type: test.Record, inputs: {value: sum.value}}
)");
  RunOptions options;
  options.threads = 2;
  REQUIRE(run_graph(g, options).ok);
  REQUIRE(g_log.seen.size() == 25);
  // tick t joins t (slow) with t + 1000 (fast): a mix-up of ticks would show.
  for (const auto& [tick, value] : g_log.seen) CHECK(value == Approx(2.0 * double(tick) + 1000));
}

TEST_CASE_METHOD(Fixture, "no more than max_in_flight ticks are in flight") {
  auto g = load(R"(
nodes:
  enter: {type: test.Enter, params: {count: 60}}
  work: {type: test.Spin, params: {milliseconds: 1, sleep: true}, inputs: {value: enter.value}}
  record: {type: test.Record, params: {leave: true, wait_for_in_flight: 3}, inputs: {value: work.value}}
)");
  RunOptions options;
  options.threads = 2;
  options.max_in_flight = 3;
  REQUIRE(run_graph(g, options).ok);
  CHECK(g_log.seen.size() == 60);
  CHECK(g_log.max_in_flight.load() == 3);  // reached, and never exceeded
}

TEST_CASE_METHOD(Fixture, "a feedback edge carries tick t to tick t + 1, seeded at tick 0") {
  // x(t) = x(t-1) + value(t) + 1 with x(-1) = seed = 10: x(t) = 10 + sum_{k<=t} (k + 1)
  auto g = load(R"(
nodes:
  count: {type: test.Counter, params: {count: 8}}
  accumulate:
    type: test.Add
    params: {amount: 1}
    inputs:
      value: count.value
      other: {from: accumulate.value, feedback: true, seed: 10}
  record: {type: test.Record, inputs: {value: accumulate.value}}
)");
  RunOptions options;
  options.threads = 2;
  REQUIRE(run_graph(g, options).ok);
  REQUIRE(g_log.seen.size() == 8);
  double x = 10;
  for (std::size_t t = 0; t < 8; ++t) {
    x += double(t) + 1;
    CHECK(g_log.seen[t].second == Approx(x));
  }
}

TEST_CASE_METHOD(Fixture, "a failing node stops the run, names node, type and tick, and every node is closed") {
  auto g = load(R"(
nodes:
  enter: {type: test.Enter, params: {count: 1000000}}
  fail: {type: test.Fail, params: {at: 5}, inputs: {value: enter.value}}
  slow: {type: test.Spin, params: {milliseconds: 5, sleep: true}, inputs: {value: fail.value}}
  record: {type: test.Record, inputs: {value: slow.value}}
)");
  RunOptions options;
  options.threads = 2;
  const auto start = std::chrono::steady_clock::now();
  RunReport report = run_graph(g, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK_FALSE(report.ok);
  CHECK(report.error == "node 'fail' (test.Fail) failed at tick 5: injected failure");
  CHECK(report.error_tick == 5);
  CHECK(seconds < 1.0);
  CHECK(g_log.closed == 2);  // enter and record: the two that count closes
  for (const auto& [tick, value] : g_log.seen) CHECK(tick < 5);
}

TEST_CASE_METHOD(Fixture, "a path that matches no image is refused when the graph is loaded, at the parameter") {
  LoadResult r = load_graph_text(R"(nodes:
  read: {type: image.Read, params: {path: /nonexistent/*.png}}
  write: {type: image.Write, params: {path: "/tmp/never_{tick}.png"}, inputs: {image: read.image}}
)",
                                 "test.yaml", registry);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(format_diagnostic(r.diagnostics[0]) ==
        "test.yaml:2:43: error: node 'read' (image.Read): parameter 'path': no images match '/nonexistent/*.png'");
}

TEST_CASE_METHOD(Fixture, "an exception in open() is reported and nothing runs") {
  // The file is there when the graph is checked and gone when it opens.
  const auto file = std::filesystem::temp_directory_path() / "visatec_open_failure.png";
  cv::imwrite(file.string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)));
  auto g = load(R"(nodes:
  read: {type: image.Read, params: {path: )" + file.string() + R"(}}
  write: {type: image.Write, params: {path: "/tmp/never_{tick}.png"}, inputs: {image: read.image}}
)");
  std::filesystem::remove(file);
  RunReport report = run_graph(g, RunOptions{});
  CHECK_FALSE(report.ok);
  CHECK(report.error == "node 'read' (image.Read) failed to open: no images match '" + file.string() + "'");
  CHECK(report.ticks == 0);
}

TEST_CASE_METHOD(Fixture, "max_ticks and the interrupt flag end an endless stream") {
  auto g = load(R"(
nodes:
  count: {type: test.Counter, params: {count: 0}}
  record: {type: test.Record, inputs: {value: count.value}}
)");
  RunOptions options;
  options.threads = 2;
  options.max_ticks = 7;
  RunReport report = run_graph(g, options);
  CHECK(report.ok);
  CHECK(report.ticks == 7);
  CHECK(g_log.seen.size() == 7);

  g_log.reset();
  std::atomic<bool> interrupt{false};
  options.max_ticks = -1;
  options.interrupt = &interrupt;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    interrupt = true;
  });
  report = run_graph(g, options);
  stopper.join();
  CHECK(report.ok);
  CHECK(report.interrupted);
  CHECK(report.ticks > 0);
  CHECK(std::int64_t(g_log.seen.size()) == report.ticks);
}

TEST_CASE_METHOD(Fixture, "a trace has one X event per node per tick and parses as JSON") {
  auto g = load(R"(
graph: traced
nodes:
  count: {type: test.Counter, params: {count: 12}}
  a: {type: test.Add, inputs: {value: count.value}}
  b: {type: test.Spin, params: {milliseconds: 0.2}, inputs: {value: count.value}}
  record: {type: test.Record, inputs: {value: a.value}}
)");
  std::filesystem::remove_all(std::filesystem::temp_directory_path() / "visatec_trace_dir");
  // The folder does not exist yet: writing the trace creates it.
  const auto file = std::filesystem::temp_directory_path() / "visatec_trace_dir" / "trace.json";
  RunOptions options;
  options.threads = 2;
  options.trace_file = file;
  REQUIRE(run_graph(g, options).ok);
  std::ifstream in(file);
  auto doc = nlohmann::json::parse(in);
  std::map<std::string, std::set<std::int64_t>> ticks;
  int events = 0;
  for (const auto& e : doc["traceEvents"]) {
    if (e["ph"] != "X") continue;
    ++events;
    CHECK(e.contains("ts"));
    CHECK(e.contains("dur"));
    CHECK(e["tid"].get<int>() >= 0);
    CHECK(e["tid"].get<int>() < 2);
    ticks[e["name"]].insert(e["args"]["tick"].get<std::int64_t>());
  }
  CHECK(events == 4 * 12);
  for (const auto& [node, set] : ticks) CHECK(set.size() == 12);
  CHECK(doc["traceEvents"][0].contains("cat"));

  Trace trace = read_trace(file);
  TraceSummary summary = summarize_trace(trace);
  CHECK(summary.ticks == 12);
  REQUIRE(summary.nodes.size() == 4);
  CHECK(summary.nodes.front().node == "b");  // the spinning node costs most
  CHECK(summary.critical_path == std::vector<std::string>{"count", "b"});
  std::filesystem::remove(file);
}

TEST_CASE("trace summary statistics on a hand-made trace") {
  Trace t;
  t.wall_us = 10000;
  for (int i = 0; i < 20; ++i) t.events.push_back({"n", "T", i, 0, double(i) * 400, 100.0 * (i + 1)});
  t.nodes = {"n"};
  TraceSummary s = summarize_trace(t);
  REQUIRE(s.nodes.size() == 1);
  CHECK(s.nodes[0].calls == 20);
  CHECK(s.nodes[0].total_ms == Approx(21.0));  // 0.1 * (1 + ... + 20)
  CHECK(s.nodes[0].p50_ms == Approx(1.0));
  CHECK(s.nodes[0].p95_ms == Approx(1.9));
  CHECK(s.nodes[0].max_ms == Approx(2.0));
  CHECK(s.nodes[0].share == Approx(2.1));
}

TEST_CASE("a malformed trace file is one clear error") {
  const auto file = std::filesystem::temp_directory_path() / "visatec_bad_trace.json";
  std::ofstream(file) << "{\"traceEvents\": [ {\"ph\": \"X\", ";
  CHECK_THROWS_WITH(read_trace(file), Catch::Contains("not a JSON trace"));
  std::filesystem::remove(file);
}
