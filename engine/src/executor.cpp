#include "visatec/engine/executor.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "trace_recorder.hpp"
#include "visatec/engine/node.hpp"

namespace visatec {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kNoLastTick = std::numeric_limits<std::int64_t>::max();

// The inputs of one job. oneTBB copies a job at every hop, so a copy must be
// cheap: one value inline (most nodes), more in a shared block. A job is
// filled by its creator before it is put and only read afterwards, so sharing
// the block between copies is safe.
class ValueArray {
 public:
  ValueArray() = default;
  explicit ValueArray(std::size_t size) : size_(size) {
    if (size > 1) many_ = std::make_shared<std::vector<Value>>(size);
  }
  Value* data() { return size_ > 1 ? many_->data() : &single_; }
  const Value* data() const { return size_ > 1 ? many_->data() : &single_; }
  Value& operator[](std::size_t i) { return data()[i]; }
  const Value& operator[](std::size_t i) const { return data()[i]; }
  std::size_t size() const { return size_; }

 private:
  Value single_;
  std::shared_ptr<std::vector<Value>> many_;
  std::size_t size_ = 0;
};

// A node's outputs for one call, on the stack for up to eight ports.
class OutputBuffer {
 public:
  explicit OutputBuffer(std::size_t size) : size_(size) {
    if (size > inline_.size()) heap_.resize(size);
  }
  Value* data() { return size_ > inline_.size() ? heap_.data() : inline_.data(); }
  Value& operator[](std::size_t i) { return data()[i]; }
  void clear() {
    for (std::size_t i = 0; i < size_; ++i) data()[i] = Value();
  }

 private:
  std::array<Value, 8> inline_;
  std::vector<Value> heap_;
  std::size_t size_;
};

// What a node's tbb body receives: a tick and its joined inputs.
struct Job {
  std::int64_t tick = 0;
  ValueArray inputs;
};

struct Consumer {
  int node = 0;
  int port = 0;
  bool feedback = false;
};

struct RuntimeNode {
  const NodeDefinition* definition = nullptr;
  const NodeSpec* spec = nullptr;
  int index = 0;
  // Copied out of the spec so the per-tick path touches one object.
  std::size_t input_count = 0;
  std::size_t output_count = 0;
  std::size_t primary_input_count = 0;
  std::vector<char> required;  // per input: not optional
  std::unique_ptr<Node> instance;
  std::vector<std::vector<Consumer>> consumers;  // per output port
  std::vector<bool> connected;                    // per input port
  int expected_arrivals = 0;  // connected inputs, plus the tick trigger for roots
  bool triggered = false;     // no ordinary inputs: the tick generator drives it
  bool serial = true;
  bool direct = false;        // one in-order arrival: no join needed
  bool terminal = false;      // no ordinary consumers: its completion ends the tick
  bool opened = false;

  // The join by tick (and the reordering for serial nodes).
  struct Pending {
    ValueArray inputs;
    int arrived = 0;
  };
  std::mutex mutex;
  std::map<std::int64_t, Pending> pending;
  std::int64_t next_release = 0;
  std::unique_ptr<tbb::flow::function_node<Job, Job>> body;
  // The consumer fed through a real flow-graph edge: the body returns its job,
  // which lets oneTBB run it next on the same thread (task bypass) instead of
  // spawning a task. Other consumers are reached by explicit puts.
  int primary = -1;
  int primary_port = -1;
};

class GraphRun {
 public:
  GraphRun(const GraphDefinition& graph, const RunOptions& options) : graph_(graph), options_(options) {}

  RunReport run() {
    const auto start = Clock::now();
    if (!options_.trace_file.empty()) recorder_ = std::make_unique<detail::TraceRecorder>();
    build_nodes();
    if (open_nodes()) {
      tbb::task_arena arena(threads_);
      arena.execute([&] { execute(); });
    }
    close_nodes();
    report_.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const std::int64_t last = last_tick_.load();
    report_.ticks = last == kNoLastTick ? issued_.load() : std::min<std::int64_t>(issued_.load(), last + 1);
    if (options_.interrupt && options_.interrupt->load()) report_.interrupted = true;
    if (recorder_) write_trace_file(start);
    return report_;
  }

  void set_threads(int threads, int max_in_flight) {
    threads_ = threads;
    max_in_flight_ = max_in_flight;
  }

 private:
  void build_nodes() {
    nodes_.reserve(graph_.nodes().size());
    for (const auto& def : graph_.nodes()) {
      auto n = std::make_unique<RuntimeNode>();
      n->definition = &def;
      n->spec = def.spec;
      n->index = int(nodes_.size());
      n->consumers.resize(def.spec->outputs().size());
      n->connected.assign(def.spec->inputs().size(), false);
      n->input_count = def.spec->inputs().size();
      n->output_count = def.spec->outputs().size();
      for (const auto& in : def.spec->inputs()) n->required.push_back(in.optional ? 0 : 1);
      n->serial = !def.spec->is_concurrent();
      nodes_.push_back(std::move(n));
    }
    std::vector<int> ordinary_inputs(nodes_.size(), 0), ordinary_consumers(nodes_.size(), 0);
    std::vector<int> producer_of_single(nodes_.size(), -1);
    // Ports are indices already: the graph resolved every name when it was built.
    for (const auto& e : graph_.edges()) {
      const int from = e.from.node, to = e.to.node, out = e.from.port, in = e.to.port;
      RuntimeNode& producer = *nodes_[from];
      RuntimeNode& consumer = *nodes_[to];
      producer.consumers[out].push_back(Consumer{to, in, e.feedback});
      consumer.connected[in] = true;
      consumer.expected_arrivals += 1;
      if (!e.feedback) {
        ordinary_inputs[to] += 1;
        ordinary_consumers[from] += 1;
        producer_of_single[to] = from;
      }
      if (e.feedback) seeds_.push_back({to, in, e.seed});
    }
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      RuntimeNode& n = *nodes_[i];
      n.triggered = ordinary_inputs[i] == 0;
      if (n.triggered) n.expected_arrivals += 1;
      n.terminal = ordinary_consumers[i] == 0;
      // A single arrival needs no join; it arrives in tick order when it comes
      // from the generator or from a serial producer.
      const bool in_order = n.triggered || (producer_of_single[i] >= 0 && nodes_[producer_of_single[i]]->serial);
      n.direct = n.expected_arrivals == 1 && (in_order || !n.serial);
      if (n.triggered) roots_.push_back(int(i));
      if (n.terminal) terminals_ += 1;
    }
    for (auto& n : nodes_)
      for (const auto& consumers : n->consumers)
        for (const Consumer& c : consumers)
          if (n->primary < 0 && !c.feedback && nodes_[c.node]->direct) {
            n->primary = c.node;
            n->primary_input_count = nodes_[c.node]->input_count;
            n->primary_port = c.port;
          }
  }

  bool open_nodes() {
    for (auto& n : nodes_) {
      try {
        n->instance = n->spec->make()();
        if (!n->instance) throw std::runtime_error("its factory made no node");
        n->instance->open(OpenContext(*n->spec, n->definition->id, n->definition->params, graph_.directory()));
        n->opened = true;
      } catch (const std::exception& e) {
        fail(*n, -1, std::string("failed to open: ") + e.what());
        return false;
      } catch (...) {  // plugin code may throw anything; it must not end the program
        fail(*n, -1, "failed to open: an unknown exception");
        return false;
      }
    }
    return true;
  }

  void close_nodes() {
    for (auto& n : nodes_) {
      if (!n->opened) continue;
      try {
        n->instance->close();
      } catch (const std::exception& e) {
        if (report_.ok) fail(*n, -1, std::string("failed to close: ") + e.what());
      } catch (...) {
        if (report_.ok) fail(*n, -1, "failed to close: an unknown exception");
      }
    }
  }

  void execute() {
    tbb::flow::graph g;
    graph_ptr_ = &g;
    for (auto& n : nodes_) {
      RuntimeNode* node = n.get();
      const std::size_t concurrency = node->serial ? tbb::flow::serial : tbb::flow::unlimited;
      node->body = std::make_unique<tbb::flow::function_node<Job, Job>>(
          g, concurrency, [this, node](const Job& job) { return process(*node, job); });
    }
    for (auto& n : nodes_)
      if (n->primary >= 0) tbb::flow::make_edge(*n->body, *nodes_[n->primary]->body);
    for (const auto& seed : seeds_) arrive(seed.node, 0, seed.port, seed.value);

    std::int64_t next_tick = 0;
    tbb::flow::input_node<Job> generator(g, [&](tbb::flow_control& control) -> Job {
      const bool interrupted = options_.interrupt && options_.interrupt->load();
      const bool limit = options_.max_ticks >= 0 && next_tick >= options_.max_ticks;
      if (interrupted || limit || next_tick > last_tick_.load()) {
        control.stop();
        return {};
      }
      issued_.store(next_tick + 1);
      return Job{next_tick++, {}};
    });
    limiter_ = std::make_unique<tbb::flow::limiter_node<Job>>(g, std::size_t(max_in_flight_));
    tbb::flow::make_edge(generator, *limiter_);
    tbb::flow::broadcast_node<Job> ticks(g);
    tbb::flow::make_edge(*limiter_, ticks);
    // Roots that also join feedback values go through one dispatcher.
    tbb::flow::function_node<Job> dispatcher(g, tbb::flow::unlimited, [this](const Job& job) {
      for (int r : roots_)
        if (!nodes_[r]->direct) arrive(r, job.tick, -1, Value());
    });
    bool need_dispatcher = false;
    for (int r : roots_) {
      if (nodes_[r]->direct) {
        tbb::flow::make_edge(ticks, *nodes_[r]->body);
      } else {
        need_dispatcher = true;
      }
    }
    if (need_dispatcher) tbb::flow::make_edge(ticks, dispatcher);
    generator.activate();
    g.wait_for_all();
    graph_ptr_ = nullptr;
    for (auto& n : nodes_) n->body.reset();
    limiter_.reset();
  }

  // A value (or the tick trigger, port -1) reaches node `to` for `tick`.
  void arrive(int to, std::int64_t tick, int port, Value value) {
    RuntimeNode& n = *nodes_[to];
    const std::size_t inputs = n.input_count;
    if (n.direct) {
      Job job{tick, ValueArray(inputs)};
      if (port >= 0) job.inputs[port] = std::move(value);
      n.body->try_put(std::move(job));
      return;
    }
    std::lock_guard<std::mutex> lock(n.mutex);
    auto& slot = n.pending[tick];
    if (slot.inputs.size() != inputs) slot.inputs = ValueArray(inputs);
    if (port >= 0) slot.inputs[port] = std::move(value);
    slot.arrived += 1;
    if (!n.serial) {
      if (slot.arrived == n.expected_arrivals) {
        n.body->try_put(Job{tick, std::move(slot.inputs)});
        n.pending.erase(tick);
      }
      return;
    }
    // Serial nodes get their ticks in order: release every complete tick from
    // the next expected one on.
    for (auto it = n.pending.find(n.next_release); it != n.pending.end() && it->second.arrived == n.expected_arrivals;
         it = n.pending.find(n.next_release)) {
      n.body->try_put(Job{it->first, std::move(it->second.inputs)});
      n.pending.erase(it);
      n.next_release += 1;
    }
  }

  Job process(RuntimeNode& n, const Job& job) {
    const std::size_t outputs = n.output_count;
    OutputBuffer out(outputs);
    // Ticks after the last one are skipped, but not a node's earlier ticks:
    // a concurrent node may see tick 5 (and stop) before ticks 3 and 4.
    const bool skip = failed_.load(std::memory_order_relaxed) ||
                      job.tick > last_tick_.load(std::memory_order_relaxed) || !has_required(n, job);
    if (!skip) {
      ProcessContext context(*n.spec, job.tick, job.inputs.data(), out.data());
      const auto t0 = recorder_ ? Clock::now() : Clock::time_point();
      try {
        n.instance->process(context);
      } catch (const std::exception& e) {
        fail(n, job.tick, e.what());
        out.clear();
      } catch (...) {
        fail(n, job.tick, "unknown exception");
        out.clear();
      }
      if (recorder_)
        recorder_->record(n.index, job.tick, tbb::this_task_arena::current_thread_index(), t0, Clock::now());
      if (context.stop_requested()) {
        std::int64_t last = last_tick_.load();
        while (job.tick < last && !last_tick_.compare_exchange_weak(last, job.tick)) {
        }
      }
    }
    Job next;
    if (n.primary >= 0) next = Job{job.tick, ValueArray(n.primary_input_count)};
    for (std::size_t o = 0; o < outputs; ++o) {
      const auto& consumers = n.consumers[o];
      for (std::size_t k = 0; k < consumers.size(); ++k) {
        const Consumer& c = consumers[k];
        // The last consumer takes the value itself: one reference count less per hop.
        Value value = k + 1 == consumers.size() ? std::move(out[o]) : out[o];
        if (c.node == n.primary && c.port == n.primary_port && !c.feedback) next.inputs[c.port] = std::move(value);
        else arrive(c.node, c.feedback ? job.tick + 1 : job.tick, c.port, std::move(value));
      }
    }
    if (n.terminal) complete(job.tick);
    return next;
  }

  bool has_required(const RuntimeNode& n, const Job& job) const {
    for (std::size_t i = 0; i < n.input_count; ++i)
      if (n.required[i] && job.inputs[i].empty()) return false;
    return true;
  }

  // A tick is done when every terminal node has finished it.
  void complete(std::int64_t tick) {
    if (terminals_ > 1) {
      std::lock_guard<std::mutex> lock(completion_mutex_);
      int& done = completions_[tick];
      if (++done < terminals_) return;
      completions_.erase(tick);
    }
    limiter_->decrementer().try_put(tbb::flow::continue_msg());
  }

  void fail(RuntimeNode& n, std::int64_t tick, const std::string& what) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!report_.ok) return;  // the first failure is the one reported
    report_.ok = false;
    report_.error_node = n.definition->id;
    report_.error_tick = tick;
    report_.error = "node '" + n.definition->id + "' (" + n.spec->type() + ")" +
                    (tick >= 0 ? " failed at tick " + std::to_string(tick) + ": " : " ") + what;
    failed_.store(true);
    // open() and close() failures (tick -1) happen outside the run: they do
    // not change how many ticks ran.
    if (tick >= 0) {
      std::int64_t last = last_tick_.load();
      while (tick < last && !last_tick_.compare_exchange_weak(last, tick)) {
      }
    }
    spdlog::error("{}", report_.error);
  }

  void write_trace_file(Clock::time_point start) {
    std::vector<std::pair<std::string, std::string>> names;
    for (const auto& n : nodes_) names.emplace_back(n->definition->id, n->spec->type());
    Trace trace = recorder_->collect(start, names);
    trace.graph_name = graph_.name();
    for (const auto& n : nodes_) trace.nodes.push_back(n->definition->id);
    for (const auto& e : graph_.edges())
      trace.edges.push_back({graph_.node(e.from.node).id, graph_.node(e.to.node).id, e.feedback});
    trace.wall_us = report_.wall_seconds * 1e6;
    write_trace(trace, options_.trace_file);
  }

  struct Seed {
    int node;
    int port;
    Value value;
  };

  const GraphDefinition& graph_;
  RunOptions options_;
  int threads_ = 1;
  int max_in_flight_ = 2;
  std::vector<std::unique_ptr<RuntimeNode>> nodes_;
  std::vector<int> roots_;
  std::vector<Seed> seeds_;
  int terminals_ = 0;
  tbb::flow::graph* graph_ptr_ = nullptr;
  std::unique_ptr<tbb::flow::limiter_node<Job>> limiter_;
  std::mutex completion_mutex_;
  std::map<std::int64_t, int> completions_;
  std::atomic<std::int64_t> last_tick_{kNoLastTick};
  std::atomic<std::int64_t> issued_{0};
  std::atomic<bool> failed_{false};
  std::mutex error_mutex_;
  RunReport report_;
  std::unique_ptr<detail::TraceRecorder> recorder_;
};

}  // namespace

RunOptions merge_run_settings(const GraphDefinition& graph, RunOptions options) {
  const GraphRunSettings& run = graph.run();
  if (options.threads <= 0 && run.threads) options.threads = *run.threads;
  if (options.max_in_flight <= 0 && run.max_in_flight) options.max_in_flight = *run.max_in_flight;
  if (options.max_ticks < 0 && run.max_ticks) options.max_ticks = *run.max_ticks;
  return options;
}

RunReport run_graph(const GraphDefinition& graph, const RunOptions& options) {
  if (graph.structure_only()) {
    RunReport refused;
    refused.ok = false;
    refused.error = "graph '" + graph.name() +
                    "' was built structure only (GraphBuilder::structure_only): its option checks and feedback "
                    "seeds were not run; build it again to run it";
    return refused;
  }
  // Bounded so that 2 x threads cannot overflow (the loader allows at most 1024).
  const int threads = std::clamp(options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency())),
                                 1, 4096);
  const int in_flight = options.max_in_flight > 0 ? options.max_in_flight : 2 * threads;
  // One pool for the graph and for OpenCV's own parallel loops (OpenCV runs on
  // oneTBB here): global_control caps the workers, so --threads 1 is one core.
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  GraphRun run(graph, options);
  run.set_threads(threads, in_flight);
  return run.run();
}

}  // namespace visatec
