// The executor on graph shapes that stress the tick joins
// and the completion count (several terminals, unconnected outputs, a diamond,
// a lone source, feedback loops with several ticks in flight, concurrent nodes
// feeding serial joins), stops and failures while later ticks are in flight,
// open/close failures, and how many threads a run really uses.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <opencv2/core.hpp>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/parallel_for.hpp"

using namespace visatec;

namespace {

// What every review node saw: (tick, value) per node id, and the threads used.
struct ReviewLog {
  std::mutex mutex;
  std::map<std::string, std::vector<std::pair<std::int64_t, double>>> seen;
  std::set<std::thread::id> threads;
  std::atomic<int> closed{0};
  void record(const std::string& node, std::int64_t tick, double value) {
    std::lock_guard<std::mutex> lock(mutex);
    seen[node].emplace_back(tick, value);
    threads.insert(std::this_thread::get_id());
  }
  void reset() {
    std::lock_guard<std::mutex> lock(mutex);
    seen.clear();
    threads.clear();
    closed = 0;
  }
};
ReviewLog g_review;

void sleep_ms(double ms) { std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms)); }

// A tick no run reaches: the default of the tick parameters below. (The int
// binding of options.hpp refuses negative values, so -1 cannot say "never".)
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

// Emits the tick on two outputs; ends after `count` ticks (0: never), requests
// a stop at `stop_at`.
struct SourceOptions {
  std::int64_t count = 0;
  std::int64_t stop_at = kNever;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("count", &SourceOptions::count, "");
    s.field("stop_at", &SourceOptions::stop_at, "");
  }
};

class SourceNode : public Node {
 public:
  static constexpr Output<double> kA{"a", ""};
  static constexpr Output<double> kB{"b", ""};
  static NodeSpec spec() {
    return NodeSpec("review.Source", "tick on a and b").ports(kA, kB).options<SourceOptions>();
  }
  void open(const OpenContext& c) override {
    id_ = c.node_id();
    options_ = c.options<SourceOptions>();
  }
  void process(ProcessContext& c) override {
    g_review.record(id_, c.tick(), double(c.tick()));
    kA.send(c, double(c.tick()));
    kB.send(c, double(c.tick()));
    if (options_.count > 0 && c.tick() + 1 >= options_.count) c.end_of_stream();
    if (c.tick() == options_.stop_at) c.request_stop();
  }
  void close() override { g_review.closed += 1; }

 private:
  std::string id_;
  SourceOptions options_;
};

// value + other (when connected) + amount; sleeps `delay_ms` on every tick but
// `except`, throws at `fail_at`, requests a stop at `stop_at`.
struct SumOptions {
  double amount = 0;
  double delay_ms = 0;
  std::int64_t except = kNever;
  bool scramble = false;
  std::int64_t fail_at = kNever;
  std::int64_t stop_at = kNever;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("amount", &SumOptions::amount, "");
    s.field("delay_ms", &SumOptions::delay_ms, "");
    s.field("except", &SumOptions::except, "");
    s.field("scramble", &SumOptions::scramble, "delay by tick % 3");
    s.field("fail_at", &SumOptions::fail_at, "");
    s.field("stop_at", &SumOptions::stop_at, "");
  }
};

template <bool Concurrent>
class SumNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", ""};
  static constexpr OptionalInput<double> kOther{"other", ""};
  static constexpr Output<double> kSum{"value", ""};
  static NodeSpec spec() {
    return NodeSpec(Concurrent ? "review.ConcurrentSum" : "review.SerialSum", "value + other + amount")
        .ports(kValue, kOther, kSum)
        .options<SumOptions>()
        .concurrent(Concurrent);
  }
  void open(const OpenContext& c) override {
    id_ = c.node_id();
    options_ = c.options<SumOptions>();
  }
  void process(ProcessContext& c) override {
    const SumOptions& o = options_;
    if (c.tick() != o.except) sleep_ms(o.scramble ? o.delay_ms * double(c.tick() % 3) : o.delay_ms);
    if (c.tick() == o.fail_at) throw std::runtime_error("review failure");
    double v = kValue(c) + o.amount;
    if (const double* other = kOther.get(c)) v += *other;
    g_review.record(id_, c.tick(), v);
    kSum.send(c, v);
    if (c.tick() == o.stop_at) c.request_stop();
  }
  void close() override { g_review.closed += 1; }

 private:
  std::string id_;
  SumOptions options_;
};

template <bool Concurrent>
class SinkNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", ""};
  static constexpr OptionalInput<double> kOther{"other", ""};
  static NodeSpec spec() {
    return NodeSpec(Concurrent ? "review.ConcurrentSink" : "review.SerialSink", "records")
        .ports(kValue, kOther)
        .concurrent(Concurrent);
  }
  void open(const OpenContext& c) override { id_ = c.node_id(); }
  void process(ProcessContext& c) override {
    double v = kValue(c);
    if (const double* other = kOther.get(c)) v += *other;
    g_review.record(id_, c.tick(), v);
  }
  void close() override { g_review.closed += 1; }

 private:
  std::string id_;
};

// Throws from open() or close(), as a std::exception or as something else:
// the failures of acquiring and releasing resources that no check foresees.
enum class FailIn { None, Open, Close };

struct BadLifecycleOptions {
  FailIn fail_in = FailIn::None;
  bool non_std = false;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("fail_in", &BadLifecycleOptions::fail_in, "",
            {{"none", FailIn::None}, {"open", FailIn::Open}, {"close", FailIn::Close}});
    s.field("non_std", &BadLifecycleOptions::non_std, "throw an int");
  }
};

class BadLifecycleNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", ""};
  static NodeSpec spec() {
    return NodeSpec("review.BadLifecycle", "fails to open or close").ports(kValue).options<BadLifecycleOptions>();
  }
  void open(const OpenContext& c) override {
    options_ = c.options<BadLifecycleOptions>();
    if (options_.fail_in == FailIn::Open) raise();
  }
  void process(ProcessContext& c) override { kValue.send(c, double(c.tick())); }
  void close() override {
    g_review.closed += 1;
    if (options_.fail_in == FailIn::Close) raise();
  }

 private:
  void raise() const {
    if (options_.non_std) throw 42;
    throw std::runtime_error("lifecycle failure");
  }
  BadLifecycleOptions options_;
};

// Records its thread and the threads of an OpenCV parallel loop it runs.
class ThreadProbeNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", ""};
  static constexpr Output<double> kSame{"value", ""};
  static NodeSpec spec() {
    return NodeSpec("review.ThreadProbe", "records threads").ports(kValue, kSame).concurrent();
  }
  void process(ProcessContext& c) override {
    g_review.record("probe", c.tick(), 0);
    visatec::parallel_for(cv::Range(0, 32), [](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        {
          std::lock_guard<std::mutex> lock(g_review.mutex);
          g_review.threads.insert(std::this_thread::get_id());
        }
        sleep_ms(0.2);
      }
    });
    kSame.share(c, kValue.shared(c));
  }
};

// Aborts the test program when a run hangs, naming it: a hang must fail loudly.
class Watchdog {
 public:
  explicit Watchdog(std::string what, double seconds = 30) : what_(std::move(what)) {
    thread_ = std::thread([this, seconds] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!done_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; })) {
        std::fprintf(stderr, "HANG: %s did not finish\n", what_.c_str());
        std::abort();
      }
    });
  }
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_all();
    thread_.join();
  }

 private:
  std::string what_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;
};

struct ReviewFixture {
  Registry registry;
  ReviewFixture() {
    registry.add<SourceNode>();
    registry.add<SumNode<true>>();
    registry.add<SumNode<false>>();
    registry.add<SinkNode<true>>();
    registry.add<SinkNode<false>>();
    registry.add<BadLifecycleNode>();
    registry.add<ThreadProbeNode>();
    g_review.reset();
  }
  GraphDefinition load(const std::string& yaml) {
    LoadResult r = load_graph_text(yaml, "review.yaml", registry);
    INFO(format_diagnostics(r.diagnostics));
    REQUIRE(r.ok());
    return std::move(*r.graph);
  }
  RunReport run(const GraphDefinition& g, int threads, int in_flight, std::int64_t max_ticks = -1) {
    RunOptions options;
    options.threads = threads;
    options.max_in_flight = in_flight;
    options.max_ticks = max_ticks;
    Watchdog watchdog("run with " + std::to_string(threads) + " threads, " + std::to_string(in_flight) + " in flight");
    return run_graph(g, options);
  }
  // The ticks `node` saw, in the order it saw them.
  std::vector<std::int64_t> ticks(const std::string& node) {
    std::vector<std::int64_t> out;
    for (const auto& [t, v] : g_review.seen[node]) out.push_back(t);
    return out;
  }
  std::vector<std::int64_t> sorted_ticks(const std::string& node) {
    auto out = ticks(node);
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::vector<std::int64_t> range(std::int64_t n) {
    std::vector<std::int64_t> out;
    for (std::int64_t t = 0; t < n; ++t) out.push_back(t);
    return out;
  }
};

struct Shape {
  const char* name;
  const char* yaml;
  std::vector<std::string> serial;      // nodes that must see ticks in order
  std::vector<std::string> concurrent;  // nodes that must see every tick once, in any order
};

const std::vector<Shape> kShapes{
    {"several terminal nodes", R"(nodes:
  src: {type: review.Source}
  a: {type: review.SerialSink, inputs: {value: src.a}}
  fast: {type: review.ConcurrentSum, params: {delay_ms: 0.3, scramble: true}, inputs: {value: src.a}}
  b: {type: review.SerialSink, inputs: {value: fast.value}}
  slow: {type: review.SerialSum, params: {delay_ms: 0.2}, inputs: {value: src.b}}
  c: {type: review.ConcurrentSink, inputs: {value: slow.value}}
)",
     {"src", "a", "b", "slow"},
     {"fast", "c"}},
    {"a node whose outputs are unconnected", R"(nodes:
  src: {type: review.Source}
  dead_end: {type: review.ConcurrentSum, params: {delay_ms: 0.3, scramble: true}, inputs: {value: src.b}}
  serial_dead_end: {type: review.SerialSum, inputs: {value: dead_end.value}}
  sink: {type: review.SerialSink, inputs: {value: src.a}}
)",
     {"src", "serial_dead_end", "sink"},
     {"dead_end"}},
    {"a source feeding two branches that rejoin", R"(nodes:
  src: {type: review.Source}
  left: {type: review.ConcurrentSum, params: {delay_ms: 0.4, scramble: true}, inputs: {value: src.a}}
  right: {type: review.SerialSum, params: {amount: 1000}, inputs: {value: src.a}}
  join: {type: review.SerialSum, inputs: {value: left.value, other: right.value}}
  sink: {type: review.SerialSink, inputs: {value: join.value}}
)",
     {"src", "right", "join", "sink"},
     {"left"}},
    {"a graph whose only node is a source", R"(nodes:
  src: {type: review.Source}
)",
     {"src"},
     {}},
    {"concurrent nodes feeding a serial join", R"(nodes:
  src: {type: review.Source}
  c1: {type: review.ConcurrentSum, params: {delay_ms: 0.5, scramble: true}, inputs: {value: src.a}}
  c2: {type: review.ConcurrentSum, params: {delay_ms: 0.3}, inputs: {value: src.b}}
  c3: {type: review.ConcurrentSum, params: {delay_ms: 0.2, scramble: true}, inputs: {value: c2.value}}
  join: {type: review.SerialSum, inputs: {value: c1.value, other: c3.value}}
  sink: {type: review.ConcurrentSink, inputs: {value: join.value}}
)",
     {"src", "join"},
     {"c1", "c2", "c3", "sink"}},
    {"a feedback loop through a concurrent node", R"(nodes:
  src: {type: review.Source}
  acc:
    type: review.SerialSum
    inputs: {value: src.a, other: {from: loop.value, feedback: true, seed: 0}}
  loop: {type: review.ConcurrentSum, params: {delay_ms: 0.3, scramble: true}, inputs: {value: acc.value}}
  sink: {type: review.SerialSink, inputs: {value: loop.value}}
  side: {type: review.ConcurrentSink, inputs: {value: src.b}}
)",
     {"src", "acc", "sink"},
     {"loop", "side"}},
    {"a concurrent node closing a loop on itself", R"(nodes:
  src: {type: review.Source}
  self:
    type: review.ConcurrentSum
    params: {amount: 1}
    inputs: {value: src.a, other: {from: self.value, feedback: true, seed: 0}}
  sink: {type: review.SerialSink, inputs: {value: self.value}}
)",
     {"src", "sink"},
     {"self"}},
};

}  // namespace

TEST_CASE_METHOD(ReviewFixture, "every tick reaches every node of every graph shape, for any threads and in-flight limit") {
  constexpr std::int64_t kTicks = 14;
  for (const Shape& shape : kShapes) {
    const GraphDefinition g = load(shape.yaml);
    for (int threads : {1, 2, 4})
      for (int in_flight : {1, 3, 8}) {
        g_review.reset();
        INFO(shape.name << " with " << threads << " threads and " << in_flight << " in flight");
        RunReport report = run(g, threads, in_flight, kTicks);
        REQUIRE(report.ok);
        CHECK(report.ticks == kTicks);
        for (const auto& node : shape.serial) {
          INFO("serial node " << node);
          CHECK(ticks(node) == range(kTicks));
        }
        for (const auto& node : shape.concurrent) {
          INFO("concurrent node " << node);
          CHECK(sorted_ticks(node) == range(kTicks));
        }
        CHECK(g_review.closed == int(g.nodes().size()));
      }
  }
}

TEST_CASE_METHOD(ReviewFixture, "values are joined by tick and fed back tick to tick under concurrency") {
  auto check_values = [&](const std::string& yaml, const std::string& node, auto expected) {
    const GraphDefinition g = load(yaml);
    for (int in_flight : {1, 4, 8}) {
      g_review.reset();
      INFO(node << " with " << in_flight << " in flight");
      REQUIRE(run(g, 4, in_flight, 12).ok);
      REQUIRE(g_review.seen[node].size() == 12);
      std::map<std::int64_t, double> by_tick(g_review.seen[node].begin(), g_review.seen[node].end());
      for (const auto& [t, v] : by_tick) CHECK(v == Approx(expected(double(t))));
    }
  };
  // The diamond: left(t) = t, right(t) = t + 1000, join = 2t + 1000.
  check_values(kShapes[2].yaml, "join", [](double t) { return 2 * t + 1000; });
  // acc(t) = t + acc(t - 1), seed 0: the triangular numbers.
  check_values(kShapes[5].yaml, "acc", [](double t) { return t * (t + 1) / 2; });
  // self(t) = t + self(t - 1) + 1, seed 0: (t + 1)(t + 2) / 2.
  check_values(kShapes[6].yaml, "self", [](double t) { return (t + 1) * (t + 2) / 2; });
}

TEST_CASE_METHOD(ReviewFixture, "a concurrent node requesting a stop does not lose the earlier ticks still queued for it") {
  // Tick 5 overtakes ticks 0-4 (they sleep 40 ms upstream), so the stopper
  // handles tick 5 first. The earlier ticks are before the stop and must still
  // be processed; they used to be skipped because the node was marked finished.
  const GraphDefinition g = load(R"(nodes:
  src: {type: review.Source}
  delay: {type: review.ConcurrentSum, params: {delay_ms: 40, except: 5}, inputs: {value: src.a}}
  stopper: {type: review.ConcurrentSum, params: {stop_at: 5}, inputs: {value: delay.value}}
  sink: {type: review.SerialSink, inputs: {value: stopper.value}}
)");
  RunReport report = run(g, 8, 8);
  REQUIRE(report.ok);
  CHECK(report.ticks == 6);
  CHECK(sorted_ticks("stopper") == range(6));
  CHECK(ticks("sink") == range(6));
}

TEST_CASE_METHOD(ReviewFixture, "a serial node requesting a stop while later ticks are in flight ends the run at its tick") {
  const GraphDefinition g = load(R"(nodes:
  src: {type: review.Source}
  work: {type: review.ConcurrentSum, params: {delay_ms: 1, scramble: true}, inputs: {value: src.a}}
  stopper: {type: review.SerialSum, params: {stop_at: 7}, inputs: {value: work.value}}
  sink: {type: review.SerialSink, inputs: {value: stopper.value}}
  other_sink: {type: review.SerialSink, inputs: {value: src.b}}
)");
  for (int in_flight : {1, 2, 6}) {
    g_review.reset();
    RunReport report = run(g, 4, in_flight);
    REQUIRE(report.ok);
    CHECK(report.ticks == 8);
    CHECK(ticks("stopper") == range(8));
    CHECK(ticks("sink") == range(8));
    // The source ran ahead (within the in-flight limit) but nothing after the stop tick reached a sink.
    CHECK(ticks("src").size() <= std::size_t(8 + in_flight));
    for (auto t : ticks("other_sink")) CHECK(t <= 7 + in_flight);
  }
}

TEST_CASE_METHOD(ReviewFixture, "a failure with ticks in flight, several terminals and a feedback loop ends the run") {
  const GraphDefinition g = load(R"(nodes:
  src: {type: review.Source}
  acc:
    type: review.ConcurrentSum
    params: {fail_at: 4}
    inputs: {value: src.a, other: {from: loop.value, feedback: true, seed: 0}}
  loop: {type: review.ConcurrentSum, params: {delay_ms: 0.5, scramble: true}, inputs: {value: acc.value}}
  a: {type: review.SerialSink, inputs: {value: loop.value}}
  b: {type: review.ConcurrentSum, params: {delay_ms: 2}, inputs: {value: src.b}}
  c: {type: review.SerialSink, inputs: {value: b.value}}
)");
  for (int in_flight : {1, 8}) {
    g_review.reset();
    RunReport report = run(g, 4, in_flight);
    CHECK_FALSE(report.ok);
    CHECK(report.error == "node 'acc' (review.ConcurrentSum) failed at tick 4: review failure");
    CHECK(report.ticks == 5);
    CHECK(ticks("a") == range(4));
    CHECK(g_review.closed == int(g.nodes().size()));
  }
}

TEST_CASE_METHOD(ReviewFixture, "failures in open and close are reported, also when they are not std::exceptions") {
  for (bool non_std : {false, true}) {
    const std::string flag = non_std ? "true" : "false";
    g_review.reset();
    RunReport open_report = run(load(R"(nodes:
  first: {type: review.Source}
  bad: {type: review.BadLifecycle, params: {fail_in: open, non_std: )" + flag + R"(}}
  never: {type: review.SerialSink, inputs: {value: bad.value}}
)"),
                                2, 2, 5);
    CHECK_FALSE(open_report.ok);
    CHECK(open_report.error ==
          std::string("node 'bad' (review.BadLifecycle) failed to open: ") + (non_std ? "an unknown exception" : "lifecycle failure"));
    CHECK(open_report.ticks == 0);
    CHECK(g_review.closed == 1);  // `first` was opened, so it is closed; `bad` and `never` were not
    CHECK(g_review.seen.empty());

    g_review.reset();
    RunReport close_report = run(load(R"(nodes:
  bad: {type: review.BadLifecycle, params: {fail_in: close, non_std: )" + flag + R"(}}
  sink: {type: review.SerialSink, inputs: {value: bad.value}}
)"),
                                 2, 2, 9);
    CHECK_FALSE(close_report.ok);
    CHECK(close_report.error ==
          std::string("node 'bad' (review.BadLifecycle) failed to close: ") + (non_std ? "an unknown exception" : "lifecycle failure"));
    CHECK(close_report.ticks == 9);  // the run itself completed: a close failure used to report 1 tick
    CHECK(ticks("sink") == range(9));
    CHECK(g_review.closed == 2);  // both closed, the failing one included
  }
}

TEST_CASE_METHOD(ReviewFixture, "one thread means one thread, OpenCV's parallel loops included") {
  const GraphDefinition g = load(R"(nodes:
  src: {type: review.Source}
  left: {type: review.ThreadProbe, inputs: {value: src.a}}
  right: {type: review.ConcurrentSum, params: {delay_ms: 0.5}, inputs: {value: src.b}}
  sink: {type: review.SerialSink, inputs: {value: left.value, other: right.value}}
)");
  REQUIRE(run(g, 1, 4, 6).ok);
  CHECK(g_review.threads == std::set<std::thread::id>{std::this_thread::get_id()});
  g_review.reset();
  REQUIRE(run(g, 2, 4, 6).ok);
  CHECK(g_review.threads.size() <= 2);
  CHECK(g_review.threads.size() >= 1);
}

TEST_CASE_METHOD(ReviewFixture, "an in-flight limit far above the tick count is harmless") {
  const GraphDefinition g = load("nodes:\n  src: {type: review.Source}\n");
  RunReport report = run(g, 1, 2000000000, 3);
  REQUIRE(report.ok);
  CHECK(report.ticks == 3);
}
