// Nodes for engine tests, loaded as a plugin (so the CLI tests also exercise
// plugin loading): counters, arithmetic, delays, CPU work and failures, and a
// node type whose options have a rule and a static check.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/plugin.hpp"

namespace {

using namespace visatec;

class CounterNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("test.Counter", "Emits 0, 1, 2, ... as floats; ends after `count` values (0: never).")
        .output<double>("value", "the tick number")
        .param("count", int(10), "how many values")
        .minimum(0);
  }
  void open(const OpenContext& c) override { count_ = c.params().get_int("count"); }
  void process(ProcessContext& c) override {
    c.output("value", double(c.tick()));
    if (count_ > 0 && c.tick() + 1 >= count_) c.end_of_stream();
  }

 private:
  std::int64_t count_ = 10;
};

class AddNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("test.Add", "value + amount; with `other` connected, value + other + amount.")
        .input<double>("value", "a number")
        .optional_input<double>("other", "a second number")
        .output<double>("value", "the sum")
        .param("amount", 1.0, "what to add")
        .concurrent();
  }
  void open(const OpenContext& c) override { amount_ = c.params().get_float("amount"); }
  void process(ProcessContext& c) override {
    double v = c.input<double>("value") + amount_;
    if (c.has("other")) v += c.input<double>("other");
    c.output("value", v);
  }

 private:
  double amount_ = 1;
};

class SpinNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("test.Spin", "Busy CPU work for `milliseconds`, then passes the value on.")
        .input<double>("value", "a number")
        .output<double>("value", "the same number")
        .param("milliseconds", 10.0, "CPU time to burn")
        .param("sleep", false, "sleep instead of burning CPU")
        .concurrent();
  }
  void open(const OpenContext& c) override {
    ms_ = c.params().get_float("milliseconds");
    sleep_ = c.params().get_bool("sleep");
  }
  void process(ProcessContext& c) override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double, std::milli>(ms_);
    if (sleep_) {
      std::this_thread::sleep_until(until);
    } else {
      volatile double x = 0;
      while (std::chrono::steady_clock::now() < until)
        for (int i = 0; i < 1000; ++i) x = x + 1e-9;
    }
    c.output("value", c.input<double>("value"));
  }

 private:
  double ms_ = 10;
  bool sleep_ = false;
};

class FailNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("test.Fail", "Passes values on and throws at tick `at`.")
        .input<double>("value", "a number")
        .output<double>("value", "the same number")
        .param("at", int(3), "the tick that fails");
  }
  void open(const OpenContext& c) override { at_ = c.params().get_int("at"); }
  void process(ProcessContext& c) override {
    if (c.tick() == at_) throw std::runtime_error("injected failure");
    c.output("value", c.input<double>("value"));
  }

 private:
  std::int64_t at_ = 3;
};

// Options with a cross-parameter rule and a static check, so that the broken
// graph corpus covers the node types' own option checks.
struct ClampOptions {
  double low = 0.0;
  double high = 1.0;
  std::filesystem::path limits_file;  // must exist when set
  template <class Schema>
  static void describe(Schema& s) {
    s.field("low", &ClampOptions::low, "the smallest value let through");
    s.field("high", &ClampOptions::high, "the largest value let through");
    s.field("limits_file", &ClampOptions::limits_file, "a file that must exist (empty: none)");
    s.rule("high", [](const ClampOptions& o) {
      return o.high >= o.low ? std::string() : std::string("must be at least 'low'");
    });
    s.check([](const ClampOptions& o, OptionsCheck& c) {
      std::error_code ec;
      if (!o.limits_file.empty() && !std::filesystem::exists(o.limits_file, ec))
        c.error("limits_file", "file " + o.limits_file.string() + " does not exist");
    });
  }
};

class ClampNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kClamped{"value", "the number within [low, high]"};
  static NodeSpec spec() {
    return NodeSpec("test.Clamp", "Clamps values to [low, high].").ports(kValue, kClamped).options<ClampOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<ClampOptions>(); }
  void process(ProcessContext& c) override { kClamped.send(c, std::clamp(kValue(c), options_.low, options_.high)); }

 private:
  ClampOptions options_;
};

}  // namespace

VISATEC_PLUGIN(registry) {
  registry.add<ClampNode>();
  registry.add<CounterNode>();
  registry.add<AddNode>();
  registry.add<SpinNode>();
  registry.add<FailNode>();
}
