// The node contract: typed port constants, parameters bound to an options
// struct, rules and static checks reported where the graph wrote the value,
// and value-type names that cannot mean two C++ types.
#include <catch2/catch.hpp>

#include <array>
#include <filesystem>
#include <fstream>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"

using namespace visatec;

namespace {

enum class Shape { Square, Disc };

struct ContractOptions {
  double gain = 2.0;
  int ksize = 3;
  std::int64_t count = 10;
  bool invert = false;
  std::string label = "none";
  std::filesystem::path table;
  std::array<double, 3> offset{1, 2, 3};
  std::vector<double> weights{0.5};
  Shape shape = Shape::Disc;
  double low = 0;
  double high = 1;
  int stop_at = -1;  // negative: never

  template <class Schema>
  static void describe(Schema& s) {
    s.field("gain", &ContractOptions::gain, "output = gain x input").range(0, 10);
    s.field("ksize", &ContractOptions::ksize, "aperture").choices({1, 3, 5, 7});
    s.field("count", &ContractOptions::count, "how many").minimum(0);
    s.field("invert", &ContractOptions::invert, "negate the output");
    s.field("label", &ContractOptions::label, "a name").choices({"none", "left", "right"});
    s.field("table", &ContractOptions::table, "a lookup table file; empty: none");
    s.field("offset", &ContractOptions::offset, "x, y, z");
    s.field("weights", &ContractOptions::weights, "any number of weights").range(0, 1);
    s.field("shape", &ContractOptions::shape, "window shape", {{"square", Shape::Square}, {"disc", Shape::Disc}});
    s.field("low", &ContractOptions::low, "lower bound");
    s.field("high", &ContractOptions::high, "upper bound");
    s.field("stop_at", &ContractOptions::stop_at, "tick to stop at; < 0: never");
    s.rule("high", [](const ContractOptions& o) {
      return o.high > o.low ? std::string() : "must be above 'low' (" + std::to_string(o.low) + ")";
    });
    s.check([](const ContractOptions& o, OptionsCheck& c) {
      if (!o.table.empty() && !std::filesystem::exists(o.table))
        c.error("table", "file '" + o.table.string() + "' does not exist");
    });
  }
};

class ScaleNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr OptionalInput<double> kBias{"bias", "added when present"};
  static constexpr Output<double> kResult{"result", "gain x value (+ bias)"};
  static constexpr Output<std::string> kLabel{"label", "the label parameter"};

  static NodeSpec spec() {
    return NodeSpec("test.Scale", "scales a number").ports(kValue, kBias, kResult, kLabel).options<ContractOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<ContractOptions>(); }
  void process(ProcessContext& c) override {
    double out = options_.gain * kValue(c);
    if (const double* bias = kBias.get(c)) out += *bias;
    kResult.send(c, options_.invert ? -out : out);
    kLabel.send(c, options_.label);
  }
  ContractOptions options_;
};

// Reads a port its contract does not list.
class StrayPortNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Input<double> kOther{"other", "not in the contract"};
  static NodeSpec spec() { return NodeSpec("test.StrayPort", "reads a port it did not declare").ports(kValue); }
  void process(ProcessContext& c) override { (void)kOther(c); }
};

struct Widget {
  int size = 0;
};
struct OtherWidget {
  double size = 0;
};

}  // namespace

VISATEC_VALUE_TYPE(Widget, "test_widget")

TEST_CASE("typed ports: values in and out by their declarations, optional inputs may be empty") {
  Registry registry;
  registry.add<ScaleNode>();
  const NodeSpec& spec = *registry.find_node("test.Scale");
  REQUIRE(spec.inputs().size() == 2);
  CHECK(spec.inputs()[0].name == "value");
  CHECK(spec.inputs()[0].type == "float");
  CHECK_FALSE(spec.inputs()[0].optional);
  CHECK(spec.inputs()[1].optional);
  CHECK(spec.outputs()[1].type == "string");
  CHECK(spec.input_index(&ScaleNode::kBias) == 1);
  CHECK(spec.output_index(&ScaleNode::kLabel) == 1);

  testing::NodeHarness scale(registry, "test.Scale", {{"gain", 3.0}, {"label", std::string("left")}});
  scale.set_input("value", 2.0);
  scale.process();
  CHECK(scale.output<double>("result") == 6.0);
  CHECK(scale.output<std::string>("label") == "left");
  scale.set_input("bias", 0.5);
  scale.process();
  CHECK(scale.output<double>("result") == 6.5);
}

TEST_CASE("typed ports: a port missing from the contract is a clear error, not a wrong index") {
  Registry registry;
  registry.add<StrayPortNode>();
  testing::NodeHarness stray(registry, "test.StrayPort");
  stray.set_input("value", 1.0);
  CHECK_THROWS_WITH(stray.process(), Catch::Contains("reads input 'other', which its contract does not list"));
}

TEST_CASE("options: each field's default, type, range and choices become the contract's parameters") {
  Registry registry;
  registry.add<ScaleNode>();
  const NodeSpec& spec = *registry.find_node("test.Scale");
  auto param = [&](const char* name) {
    const ParamSpec* p = spec.find_param(name);
    REQUIRE(p != nullptr);
    return *p;
  };
  CHECK(param("gain").type == ParamType::Float);
  CHECK(std::get<double>(*param("gain").default_value) == 2.0);
  CHECK(*param("gain").maximum == 10.0);
  CHECK(param("ksize").type == ParamType::Int);
  CHECK(param("ksize").choices.size() == 4);
  CHECK(param("ksize").check(ParamValue(std::int64_t(4))).find("is not one of: 1, 3, 5, 7") != std::string::npos);
  CHECK(param("ksize").check(ParamValue(std::int64_t(5))).empty());
  CHECK(param("invert").type == ParamType::Bool);
  CHECK(param("table").path);
  CHECK(param("offset").type == ParamType::FloatList);
  CHECK(*param("offset").length == 3);
  CHECK(param("offset").check(ParamValue(std::vector<double>{1, 2})).find("needs 3 numbers, got 2") !=
        std::string::npos);
  CHECK(param("weights").check(ParamValue(std::vector<double>{0.2, 2.0})).find("outside its range") !=
        std::string::npos);
  CHECK(param("shape").type == ParamType::String);
  CHECK(std::get<std::string>(*param("shape").default_value) == "disc");
  CHECK(param("shape").check(ParamValue(std::string("round"))).find("not one of: square, disc") != std::string::npos);
}

TEST_CASE("options: binding fills the struct, resolves paths and converts names and ints") {
  Registry registry;
  registry.add<ScaleNode>();
  const NodeSpec& spec = *registry.find_node("test.Scale");
  Params params;
  for (const auto& p : spec.params()) params.set(p.name, *p.default_value);
  params.set("gain", ParamValue(std::int64_t(4)));  // an int where a float is declared
  params.set("table", ParamValue(std::string("tables/lut.csv")));
  params.set("shape", ParamValue(std::string("square")));
  params.set("offset", ParamValue(std::vector<double>{7, 8, 9}));
  auto bound = spec.options_binding()->bind(params, "/graphs/here");
  const auto& o = *static_cast<const ContractOptions*>(bound.get());
  CHECK(o.gain == 4.0);
  CHECK(o.table == std::filesystem::path("/graphs/here/tables/lut.csv"));
  CHECK(o.shape == Shape::Square);
  CHECK(o.offset == std::array<double, 3>{7, 8, 9});
  CHECK(o.ksize == 3);
  CHECK(o.label == "none");
  CHECK(o.stop_at == -1);  // a negative int binds
}

TEST_CASE("options: rules and static checks name the parameter they refuse") {
  Registry registry;
  registry.add<ScaleNode>();
  const NodeSpec& spec = *registry.find_node("test.Scale");
  Params params;
  for (const auto& p : spec.params()) params.set(p.name, *p.default_value);
  CHECK(spec.check_options(params, "/").empty());
  params.set("low", ParamValue(2.0));
  params.set("table", ParamValue(std::string("no_such_table.csv")));
  const auto problems = spec.check_options(params, "/nowhere");
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].param == "high");
  CHECK(problems[0].message.find("must be above 'low'") != std::string::npos);
  CHECK(problems[1].param == "table");
  CHECK(problems[1].message == "file '/nowhere/no_such_table.csv' does not exist");
}

TEST_CASE("options: the loader reports a rule and a static check at the parameter's line") {
  Registry registry;
  registry.add<ScaleNode>();
  const std::string yaml =
      "nodes:\n"
      "  scale:\n"
      "    type: test.Scale\n"
      "    params:\n"
      "      low: 5\n"
      "      high: 1\n"
      "      table: missing.csv\n"
      "    inputs: {value: scale.result}\n";
  LoadResult result = load_graph_text(yaml, "contract.yaml", registry, {}, "/nowhere");
  REQUIRE_FALSE(result.ok());
  std::string text = format_diagnostics(result.diagnostics);
  CHECK(text.find("contract.yaml:6:13: error: node 'scale' (test.Scale): parameter 'high': must be above 'low'") !=
        std::string::npos);
  CHECK(text.find("contract.yaml:7:14: error: node 'scale' (test.Scale): parameter 'table': file "
                  "'/nowhere/missing.csv' does not exist") != std::string::npos);
}

TEST_CASE("options: a rule on a value set with --set is reported on the command line") {
  Registry registry;
  registry.add<ScaleNode>();
  const std::string yaml =
      "nodes:\n"
      "  scale:\n"
      "    type: test.Scale\n"
      "    inputs: {value: scale.result}\n";
  LoadOptions options;
  options.overrides = {"scale.low=3"};
  LoadResult result = load_graph_text(yaml, "contract.yaml", registry, options, "/nowhere");
  REQUIRE_FALSE(result.ok());
  CHECK(format_diagnostics(result.diagnostics).find("parameter 'high': must be above 'low'") != std::string::npos);
}

TEST_CASE("value types: one name for two C++ types is an error naming both registrations") {
  Registry registry;
  registry.add_type<Widget>("a widget");
  CHECK_NOTHROW(registry.add_type<Widget>("the same widget again"));  // same C++ type: kept once
  TypeInfo clash{"test_widget", "another widget", {}, typeid(OtherWidget).name(), "plugin 'other.so'"};
  CHECK_THROWS_WITH(registry.add_type_info(clash),
                    Catch::Contains("value type 'test_widget' is registered twice for different C++ types") &&
                        Catch::Contains("by built-in") && Catch::Contains("by plugin 'other.so'"));
  CHECK(registry.find_type("test_widget")->doc == "a widget");
}
