// GraphBuilder: graphs built in code. A valid chain runs through run_graph;
// every class of problem the builder checks is one diagnostic with its message
// and its location (the caller's, or a `<builder>:...` label).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <mutex>

#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_builder.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

using namespace visatec;

namespace {

struct CountOptions {
  std::int64_t count = 3;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("count", &CountOptions::count, "how many values").minimum(0);
  }
};

class CountNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", "the tick number"};
  static NodeSpec spec() { return NodeSpec("gb.Count", "0, 1, 2, ...").ports(kValue).options<CountOptions>(); }
  void open(const OpenContext& c) override { count_ = c.options<CountOptions>().count; }
  void process(ProcessContext& c) override {
    kValue.send(c, double(c.tick()));
    if (c.tick() + 1 >= count_) c.end_of_stream();
  }

 private:
  std::int64_t count_ = 3;
};

struct ScaleOptions {
  double factor = 2.0;
  std::string mode = "mul";
  template <class Schema>
  static void describe(Schema& s) {
    s.field("factor", &ScaleOptions::factor, "the factor").range(-100, 100);
    s.field("mode", &ScaleOptions::mode, "mul or add").choices({"mul", "add"});
  }
};

class ScaleNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr OptionalInput<double> kOffset{"offset", "added when connected"};
  static constexpr Output<double> kResult{"value", "the scaled number"};
  static NodeSpec spec() {
    return NodeSpec("gb.Scale", "value x factor (+ offset)").ports(kValue, kOffset, kResult).options<ScaleOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<ScaleOptions>(); }
  void process(ProcessContext& c) override {
    const double v = options_.mode == "mul" ? kValue(c) * options_.factor : kValue(c) + options_.factor;
    kResult.send(c, v + (kOffset.has(c) ? kOffset(c) : 0.0));
  }

 private:
  ScaleOptions options_;
};

std::mutex g_collected_mutex;
std::vector<double> g_collected;

class CollectNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "what to keep"};
  static NodeSpec spec() { return NodeSpec("gb.Collect", "keeps what it sees").ports(kValue); }
  void process(ProcessContext& c) override {
    std::lock_guard<std::mutex> lock(g_collected_mutex);
    g_collected.push_back(kValue(c));
  }
};

class TextNode : public Node {
 public:
  static constexpr Output<std::string> kText{"text", "a word"};
  static NodeSpec spec() { return NodeSpec("gb.Text", "emits a word").ports(kText); }
  void process(ProcessContext& c) override { kText.send(c, "word"); }
};

struct NeedsPathOptions {
  std::string path;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &NeedsPathOptions::path, "where to read").required();
  }
};

class NeedsPathNode : public Node {
 public:
  static constexpr Output<double> kValue{"value", "a number"};
  static NodeSpec spec() { return NodeSpec("gb.NeedsPath", "needs a path").ports(kValue).options<NeedsPathOptions>(); }
  void process(ProcessContext& c) override { kValue.send(c, 1.0); }
};

// A rule over two options and a static check of a file.
struct WindowOptions {
  double low = 0.0;
  double high = 1.0;
  std::filesystem::path table;
  template <class Schema>
  static void describe(Schema& s) {
    s.field("low", &WindowOptions::low, "lower bound");
    s.field("high", &WindowOptions::high, "upper bound");
    s.field("table", &WindowOptions::table, "a file that must exist (empty: none)");
    s.rule("high", [](const WindowOptions& o) { return o.high > o.low ? std::string() : "must be above 'low'"; });
    s.check([](const WindowOptions& o, OptionsCheck& c) {
      if (!o.table.empty() && !std::filesystem::exists(o.table)) c.error("table", "the file does not exist");
    });
  }
};

class WindowNode : public Node {
 public:
  static constexpr Input<double> kValue{"value", "a number"};
  static constexpr Output<double> kResult{"value", "the number"};
  static NodeSpec spec() { return NodeSpec("gb.Window", "passes values").ports(kValue, kResult).options<WindowOptions>(); }
  void process(ProcessContext& c) override { kResult.send(c, kValue(c)); }
};

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    reg->add<CountNode>();
    reg->add<ScaleNode>();
    reg->add<CollectNode>();
    reg->add<TextNode>();
    reg->add<NeedsPathNode>();
    reg->add<WindowNode>();
    return reg;
  }();
  return *r;
}

// The one diagnostic of a build that must fail, formatted.
std::string only_error(const GraphBuilder& b) {
  BuildResult r = b.build();
  REQUIRE_FALSE(r.ok());
  INFO(format_diagnostics(r.diagnostics));
  REQUIRE(r.diagnostics.size() == 1);
  return format_diagnostic(r.diagnostics[0]);
}

// count -> scale -> collect, ready to break one way or another.
GraphBuilder chain() {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count").param("count", 5);
  b.add_node("scale", "gb.Scale").param("factor", 3.0);
  b.add_node("collect", "gb.Collect");
  b.connect("count", "value", "scale", "value");
  b.connect("scale", "value", "collect", "value");
  return b;
}

std::vector<double> run_and_collect(const GraphDefinition& graph) {
  g_collected.clear();
  RunOptions options;
  options.threads = 2;
  RunReport report = run_graph(graph, options);
  REQUIRE(report.ok);
  std::sort(g_collected.begin(), g_collected.end());
  return g_collected;
}

}  // namespace

TEST_CASE("a chain built in code runs through run_graph") {
  BuildResult r = chain().build();
  INFO(format_diagnostics(r.diagnostics));
  REQUIRE(r.ok());
  const GraphDefinition& g = *r.graph;
  CHECK(run_and_collect(g) == std::vector<double>{0, 3, 6, 9, 12});
  // Index-based: ports resolved once, ids, types and parameters kept.
  REQUIRE(g.nodes().size() == 3);
  REQUIRE(g.edges().size() == 2);
  CHECK(g.edges()[0].from == PortRef{0, 0});
  CHECK(g.edges()[0].to == PortRef{1, 0});
  CHECK(g.nodes()[1].input_edges == std::vector<int>{0, -1});  // value connected, offset not
  CHECK(g.nodes()[1].output_edges == std::vector<std::vector<int>>{{1}});
  CHECK(g.output_name(g.edges()[1].from) == "scale.value");
  CHECK(g.input(g.edges()[1].to).type == "float");
  CHECK(g.node_index("collect") == 2);
  CHECK(g.find_node("scale")->type() == "gb.Scale");
  CHECK(g.find_node("scale")->params.get_float("factor") == 3.0);
  CHECK(g.find_node("scale")->params.get_string("mode") == "mul");  // the default
  CHECK(g.find_node("nope") == nullptr);
}

TEST_CASE("a built graph runs feedback edges with a typed or a literal seed") {
  for (bool literal : {false, true}) {
    GraphBuilder b(registry());
    b.add_node("count", "gb.Count").param("count", 4);
    b.add_node("sum", "gb.Scale").param("factor", 1.0);
    b.add_node("collect", "gb.Collect");
    b.connect("count", "value", "sum", "value");
    if (literal) b.connect_feedback("sum", "value", "sum", "offset", Literal::scalar("10"));
    else b.connect_feedback("sum", "value", "sum", "offset", Value::make(10.0));
    b.connect("sum", "value", "collect", "value");
    BuildResult r = b.build();
    INFO(format_diagnostics(r.diagnostics));
    REQUIRE(r.ok());
    CHECK(r.graph->edges()[1].feedback);
    CHECK(r.graph->edges()[1].seed.get<double>() == 10.0);
    // A running sum of the ticks on top of the seed: 10, 11, 13, 16.
    CHECK(run_and_collect(*r.graph) == std::vector<double>{10, 11, 13, 16});
  }
}

TEST_CASE("a node type given as a NodeSpec needs no registry entry") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count").param("count", 2);
  b.add_node<ScaleNode>("scale").param("factor", 5.0);
  b.add_node("collect", "gb.Collect");
  b.connect("count", "value", "scale", "value").connect("scale", "value", "collect", "value");
  BuildResult r = b.build();
  REQUIRE(r.ok());
  const GraphDefinition copy = *r.graph;  // the contract travels with the graph
  r.graph.reset();
  CHECK(run_and_collect(copy) == std::vector<double>{0, 5});
  // A contract is checked as the registry would check it.
  GraphBuilder f(registry());
  f.add_node("scale", ScaleNode::spec());
  CHECK(only_error(f) == "<builder>:node 'scale': error: node 'scale': node type 'gb.Scale' has no factory");
}

TEST_CASE("diagnostics carry the caller's location, else a <builder> label") {
  GraphBuilder b(registry());
  b.add_node("x", "gb.Nope", SourceLocation{"my.yaml", 3, 5});
  CHECK(only_error(b).rfind("my.yaml:3:5: error: node 'x': unknown node type 'gb.Nope'", 0) == 0);
  GraphBuilder c(registry());
  c.add_node("x", "gb.Nope");
  CHECK(only_error(c).rfind("<builder>:node 'x': error: node 'x': unknown node type 'gb.Nope'", 0) == 0);
}

TEST_CASE("builder: unknown node type, with the nearest name") {
  GraphBuilder b(registry());
  b.add_node("scale", "gb.Scal");
  const std::string e = only_error(b);
  CHECK(e.find("node 'scale': unknown node type 'gb.Scal'; did you mean 'gb.Scale'?") != std::string::npos);
  CHECK(e.find("note: `visatec nodes` lists the node types") != std::string::npos);
}

TEST_CASE("builder: invalid and duplicate node ids") {
  GraphBuilder b(registry());
  b.add_node("my.count", "gb.Count");
  CHECK(only_error(b) == "<builder>:node 'my.count': error: node id 'my.count' must be an identifier (letters, digits, _; no dots)");
  GraphBuilder d = chain();
  d.add_node("scale", "gb.Count", SourceLocation{"g.yaml", 9, 3});
  CHECK(only_error(d) == "g.yaml:9:3: error: duplicate node id 'scale'\n  note: first defined at <builder>:node 'scale'");
}

TEST_CASE("builder: unknown parameter, with the nearest name") {
  GraphBuilder b = chain();
  b.add_node("more", "gb.Scale").param("facter", 2.0);
  b.connect("count", "value", "more", "value");
  CHECK(only_error(b) == "<builder>:node 'more' parameter 'facter': error: node 'more' (gb.Scale) has no parameter "
                         "'facter'; did you mean 'factor'? (parameters: factor, mode)");
}

TEST_CASE("builder: parameter of the wrong type, typed or literal") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count").param("count", "many");
  CHECK(only_error(b).find("node 'count': parameter 'count' expects int, got string \"many\"") != std::string::npos);
  GraphBuilder l(registry());
  l.add_node("count", "gb.Count").param("count", Literal::scalar("2.5", SourceLocation{"g.yaml", 4, 21}));
  CHECK(only_error(l) == "g.yaml:4:21: error: node 'count': parameter 'count' expects int, got '2.5'");
  // An int is a valid float.
  GraphBuilder ok = chain();
  ok.add_node("more", "gb.Scale").param("factor", 2);
  ok.add_node("last", "gb.Collect");
  ok.connect("count", "value", "more", "value").connect("more", "value", "last", "value");
  CHECK(ok.build().ok());
}

TEST_CASE("builder: parameter out of range, or not one of its choices") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count").param("count", -1);
  CHECK(only_error(b).find("node 'count': parameter 'count' = -1 is outside its range [0, inf]") != std::string::npos);
  GraphBuilder c = chain();
  c.add_node("more", "gb.Scale").param("mode", "div");
  c.connect("count", "value", "more", "value");
  CHECK(only_error(c).find("parameter 'mode' = \"div\" is not one of: mul, add") != std::string::npos);
}

TEST_CASE("builder: required parameter missing") {
  GraphBuilder b(registry());
  b.add_node("read", "gb.NeedsPath");
  CHECK(only_error(b) == "<builder>:node 'read': error: node 'read' (gb.NeedsPath) needs parameter 'path' (string): "
                         "where to read");
}

TEST_CASE("builder: the node types' own option checks") {
  GraphBuilder b = chain();
  b.add_node("window", "gb.Window").param("low", 5.0).param("high", 1.0, SourceLocation{"g.yaml", 7, 30});
  b.connect("count", "value", "window", "value");
  CHECK(only_error(b) == "g.yaml:7:30: error: node 'window' (gb.Window): parameter 'high': must be above 'low'");
  GraphBuilder c = chain();
  c.add_node("window", "gb.Window").param("table", "no/such/table.csv");
  c.connect("count", "value", "window", "value");
  CHECK(only_error(c) == "<builder>:node 'window' parameter 'table': error: node 'window' (gb.Window): parameter "
                         "'table': the file does not exist");
  // Not run on a node whose parameters are already refused.
  GraphBuilder d = chain();
  d.add_node("window", "gb.Window").param("low", 5.0).param("high", "one");
  d.connect("count", "value", "window", "value");
  CHECK(only_error(d).find("expects float, got string") != std::string::npos);
}

TEST_CASE("builder: unknown input and output ports") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count");
  b.add_node("collect", "gb.Collect");
  b.connect("count", "value", "collect", "valeu");
  BuildResult r = b.build();
  REQUIRE(r.diagnostics.size() == 2);  // and so `value` is not connected
  CHECK(format_diagnostic(r.diagnostics[0]) == "<builder>:edge count.value -> collect.valeu: error: node 'collect' "
                                               "(gb.Collect) has no input 'valeu'; did you mean 'value'? (inputs: value)");
  CHECK(r.diagnostics[1].message.find("required input 'value' (float) is not connected") != std::string::npos);
  GraphBuilder o(registry());
  o.add_node("count", "gb.Count");
  o.add_node("collect", "gb.Collect");
  o.connect("count", "values", "collect", "value");
  CHECK(only_error(o).find("node 'count' (gb.Count) has no output 'values'; did you mean 'value'? (outputs: value)") !=
        std::string::npos);
}

TEST_CASE("builder: an edge between ports of different types names both") {
  GraphBuilder b(registry());
  b.add_node("text", "gb.Text");
  b.add_node("collect", "gb.Collect");
  b.connect("text", "text", "collect", "value");
  CHECK(only_error(b).find("type mismatch: text.text is 'string' but collect.value expects 'float'") !=
        std::string::npos);
}

TEST_CASE("builder: an input connected twice") {
  GraphBuilder b = chain();
  b.connect("count", "value", "collect", "value", SourceLocation{"g.yaml", 12, 7});
  CHECK(only_error(b) == "g.yaml:12:7: error: node 'collect': input 'value' is connected twice");
}

TEST_CASE("builder: a required input left unconnected") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count");
  b.add_node("collect", "gb.Collect", SourceLocation{"g.yaml", 5, 3});
  CHECK(only_error(b) == "g.yaml:5:3: error: node 'collect' (gb.Collect): required input 'value' (float) is not "
                         "connected\n  note: value: what to keep");
}

TEST_CASE("builder: edges naming unknown nodes") {
  GraphBuilder b = chain();
  b.connect("scael", "value", "scale", "offset");
  CHECK(only_error(b).find("input 'scale.offset' reads from unknown node 'scael'; did you mean 'scale'?") !=
        std::string::npos);
  GraphBuilder t = chain();
  t.connect("count", "value", "colect", "value");
  CHECK(only_error(t) == "<builder>:edge count.value -> colect.value: error: edge count.value -> colect.value: the "
                         "graph has no node 'colect'; did you mean 'collect'?");
}

TEST_CASE("builder: a cycle without a feedback edge prints its chain of ports") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count");
  b.add_node("a", "gb.Scale");
  b.add_node("b", "gb.Scale");
  b.connect("count", "value", "a", "value");
  b.connect("a", "value", "b", "value");
  b.connect("b", "value", "a", "offset");
  const std::string e = only_error(b);
  CHECK(e.find("cycle without a feedback edge: a.value -> b.value, b.value -> a.offset") != std::string::npos);
  CHECK(e.find("note: mark one edge of the loop `feedback: true`") != std::string::npos);
}

TEST_CASE("builder: feedback edges without a seed, with a seed of the wrong type, seeds without feedback") {
  auto loop = [] {
    GraphBuilder b(registry());
    b.add_node("count", "gb.Count");
    b.add_node("sum", "gb.Scale");
    b.connect("count", "value", "sum", "value");
    return b;
  };
  GraphBuilder none = loop();
  Connection c;
  c.from_node = "sum", c.from_port = "value", c.to_node = "sum", c.to_port = "offset", c.feedback = true;
  none.connect(c);
  CHECK(only_error(none).find("feedback edge sum.value -> sum.offset has no 'seed:' (the value sum reads at tick 0)") !=
        std::string::npos);
  GraphBuilder literal = loop();
  literal.connect_feedback("sum", "value", "sum", "offset", Literal::scalar("lots", SourceLocation{"g.yaml", 8, 40}));
  CHECK(only_error(literal) ==
        "g.yaml:8:40: error: feedback seed for sum.offset is not a valid 'float': expected a number, got 'lots'");
  GraphBuilder value = loop();
  value.connect_feedback("sum", "value", "sum", "offset", Value::make(std::string("lots")));
  CHECK(only_error(value).find("feedback seed for sum.offset is not a valid 'float': it is a 'string'") !=
        std::string::npos);
  GraphBuilder plain = chain();
  Connection s;
  s.from_node = "count", s.from_port = "value", s.to_node = "scale", s.to_port = "offset", s.seed = Literal::scalar("0");
  plain.connect(s);
  CHECK(only_error(plain).find("input 'scale.offset' has a 'seed:' but is not a feedback edge") != std::string::npos);
}

TEST_CASE("builder: overrides are checked as parameters, reported with their label") {
  GraphBuilder b = chain();
  b.override_param("scale", "factor", ParamValue(500.0), "--set 'scale.factor'", SourceLocation{"g.yaml", 1, 1});
  CHECK(only_error(b) == "g.yaml:1:1: error: --set 'scale.factor': parameter 'factor' = 500 is outside its range [-100, 100]");
  GraphBuilder n = chain();
  n.override_param("scal", "factor", Literal::scalar("2"));
  CHECK(only_error(n) == "<builder>:override 'scal.factor': error: override 'scal.factor': the graph has no node "
                         "'scal'; did you mean 'scale'?");
  GraphBuilder ok = chain();
  ok.override_param("scale", "factor", Literal::scalar("-1"));
  BuildResult r = ok.build();
  REQUIRE(r.ok());
  CHECK(r.graph->find_node("scale")->params.get_float("factor") == -1.0);
}

TEST_CASE("builder: every problem at once, in the order of the calls") {
  GraphBuilder b(registry());
  b.add_node("count", "gb.Count").param("count", -2);
  b.report(Diagnostic{SourceLocation{"g.yaml", 2, 1}, "a front end's own problem", {}});
  b.add_node("scale", "gb.Scale").param("mode", "div");
  b.add_node("collect", "gb.Colect");
  b.connect("count", "value", "scale", "value");
  BuildResult r = b.build();
  REQUIRE(r.diagnostics.size() == 4);
  CHECK(r.diagnostics[0].message.find("parameter 'count' = -2") != std::string::npos);
  CHECK(r.diagnostics[1].message == "a front end's own problem");
  CHECK(r.diagnostics[2].message.find("parameter 'mode'") != std::string::npos);
  CHECK(r.diagnostics[3].message.find("unknown node type 'gb.Colect'") != std::string::npos);
}

TEST_CASE("builder: structure_only runs no option check or seed parser, and the result cannot run") {
  auto loop = [] {
    GraphBuilder b(registry());
    b.add_node("count", "gb.Count");
    b.add_node("sum", "gb.Scale");
    b.connect("count", "value", "sum", "value");
    return b;
  };
  GraphBuilder b = loop();
  b.structure_only();
  b.connect_feedback("sum", "value", "sum", "offset", Literal::scalar("lots"));  // parsed: not a float
  b.add_node("window", "gb.Window").param("low", 5.0).param("high", 1.0);        // checked: high below low
  b.connect("sum", "value", "window", "value");
  b.add_node("typo", "gb.Colect");  // the structure is still checked
  BuildResult r = b.build();
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(r.diagnostics[0].message.find("unknown node type 'gb.Colect'") != std::string::npos);

  GraphBuilder shown = loop();
  shown.structure_only().connect_feedback("sum", "value", "sum", "offset", Literal::scalar("lots"));
  BuildResult ok = shown.build();
  INFO(format_diagnostics(ok.diagnostics));
  REQUIRE(ok.ok());
  CHECK(ok.graph->structure_only());
  const RunReport report = run_graph(*ok.graph, {});
  CHECK_FALSE(report.ok);
  CHECK(report.error.find("was built structure only") != std::string::npos);
}

TEST_CASE("the engine README's example builds, and its misspelt type is reported as shown") {
  Registry builtin;
  register_builtin_nodes(builtin);
  // Relative paths resolve against directory(): the example's frames are there.
  const std::filesystem::path folder = visatec::test::scratch_folder("builder_readme");
  std::filesystem::create_directories(folder / "frames");
  REQUIRE(cv::imwrite((folder / "frames" / "000.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))));
  GraphBuilder b(builtin);
  b.directory(folder);
  b.add_node("read", "image.Read").param("path", "frames/*.png");
  b.add_node("blur", "image.GaussianBlur").param("sigma", 2.0);
  b.add_node("sobel", "image.Sobel");
  b.connect("read", "image", "blur", "image");
  b.connect("blur", "image", "sobel", "image");
  BuildResult r = b.build();
  INFO(format_diagnostics(r.diagnostics));
  REQUIRE(r.ok());
  CHECK(r.graph->edges().size() == 2);
  GraphBuilder typo(builtin);
  typo.add_node("blur", "image.GausianBlur");
  CHECK(only_error(typo).rfind("<builder>:node 'blur': error: node 'blur': unknown node type 'image.GausianBlur'; did "
                               "you mean 'image.GaussianBlur'?",
                               0) == 0);
}
