// Nodes for engine tests, loaded as a plugin (so the CLI tests also exercise
// plugin loading): counters, arithmetic, delays, CPU work and failures; robot
// commands; options checked by declaration and by code (module manifests, the
// broken-graph corpus).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/plugin.hpp"

namespace {

using namespace visatec;

struct CounterOptions {
  std::int64_t count = 10;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("count", &CounterOptions::count, "how many values").minimum(0);
  }
};

class CounterNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", "the tick number"};
  static NodeSpec spec() {
    return NodeSpec("test.Counter", "Emits 0, 1, 2, ... as floats; ends after `count` values (0: never).")
        .ports(kValue)
        .options<CounterOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<CounterOptions>(); }
  void process(ProcessContext& c) override {
    kValue.send(c, double(c.tick()));
    if (options_.count > 0 && c.tick() + 1 >= options_.count) c.end_of_stream();
  }

 private:
  CounterOptions options_;
};

struct AddOptions {
  double amount = 1;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("amount", &AddOptions::amount, "what to add");
  }
};

class AddNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr OptionalInput<double> kOther{"other", "a second number"};
  static constexpr Output<double> kSum{"value", "the sum"};
  static NodeSpec spec() {
    return NodeSpec("test.Add", "value + amount; with `other` connected, value + other + amount.")
        .ports(kValue, kOther, kSum)
        .options<AddOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<AddOptions>(); }
  void process(ProcessContext& c) override {
    double v = kValue(c) + options_.amount;
    if (const double* other = kOther.get(c)) v += *other;
    kSum.send(c, v);
  }

 private:
  AddOptions options_;
};

struct SpinOptions {
  double milliseconds = 10;
  bool sleep = false;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("milliseconds", &SpinOptions::milliseconds, "CPU time to burn");
    s.field("sleep", &SpinOptions::sleep, "sleep instead of burning CPU");
  }
};

class SpinNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kSame{"value", "the same number"};
  static NodeSpec spec() {
    return NodeSpec("test.Spin", "Busy CPU work for `milliseconds`, then passes the value on.")
        .ports(kValue, kSame)
        .options<SpinOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<SpinOptions>(); }
  void process(ProcessContext& c) override {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double, std::milli>(options_.milliseconds);
    if (options_.sleep) {
      std::this_thread::sleep_until(until);
    } else {
      volatile double x = 0;
      while (std::chrono::steady_clock::now() < until)
        for (int i = 0; i < 1000; ++i) x = x + 1e-9;
    }
    kSame.share(c, kValue.shared(c));
  }

 private:
  SpinOptions options_;
};

struct FailOptions {
  std::int64_t at = 3;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("at", &FailOptions::at, "the tick that fails");
  }
};

class FailNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kSame{"value", "the same number"};
  static NodeSpec spec() {
    return NodeSpec("test.Fail", "Passes values on and throws at tick `at`.")
        .ports(kValue, kSame)
        .options<FailOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<FailOptions>(); }
  void process(ProcessContext& c) override {
    if (c.tick() == options_.at) throw std::runtime_error("injected failure");
    kSame.share(c, kValue.shared(c));
  }

 private:
  FailOptions options_;
};

class HoldNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "any number: one command a tick"};
  static constexpr Output<RobotCommand> kCommand{"command", "hold"};
  static NodeSpec spec() { return NodeSpec("test.Hold", "A robot command to hold, every tick.").ports(kValue, kCommand); }
  void process(ProcessContext& c) override {
    (void)kValue(c);
    kCommand.send(c, RobotCommand::hold());
  }
};

// A file that must exist, said in the contract: validate checks it without code.
struct ReadTextOptions {
  std::filesystem::path path;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &ReadTextOptions::path, "a text file").existing_path().required();
  }
};

class ReadTextNode : public Node {
 public:
  static constexpr Output<std::string> kText{"text", "the file's first line"};
  static NodeSpec spec() {
    return NodeSpec("test.ReadText", "The first line of a file, every tick.").ports(kText).options<ReadTextOptions>();
  }
  void open(const OpenContext& c) override {
    std::ifstream in(c.options<ReadTextOptions>().path);
    if (!in) throw std::runtime_error("cannot open " + c.options<ReadTextOptions>().path.string());
    std::getline(in, line_);
  }
  void process(ProcessContext& c) override { kText.send(c, line_); }

 private:
  std::string line_;
};

// A rule between two parameters: code that only the plugin can run.
struct CheckedOptions {
  int low = 0;
  int high = 1;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("low", &CheckedOptions::low, "the lower bound");
    s.field("high", &CheckedOptions::high, "the upper bound");
    s.rule("high", [](const CheckedOptions& o) { return o.high > o.low ? "" : "must be above low"; });
  }
};

class CheckedNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kClamped{"value", "the number clamped to [low, high]"};
  static NodeSpec spec() {
    return NodeSpec("test.ClampInt", "Clamps a number to the integers [low, high].").ports(kValue, kClamped).options<CheckedOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<CheckedOptions>(); }
  void process(ProcessContext& c) override {
    kClamped.send(c, std::clamp(kValue(c), double(options_.low), double(options_.high)));
  }

 private:
  CheckedOptions options_;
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
  registry.add<HoldNode>();
  registry.add<ReadTextNode>();
  registry.add<CheckedNode>();
}
