// The graph loader on inputs that crashed it (uncaught
// yaml-cpp conversions, a regex stack overflow, filesystem errors), inputs it
// accepted although they are wrong (octal ints, repeated keys, absurd run
// settings) and misleading LINE:COL positions (empty values, UTF-8 text).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

using namespace visatec;

namespace {

struct Loaded {
  LoadResult result;
  std::string text;  // all diagnostics, formatted
};

// Read from tests/engine/data, where the x.png the graphs name exists: image.Read
// refuses a path that matches no file.
Loaded load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  Registry registry;
  register_builtin_nodes(registry);
  LoadOptions options;
  options.overrides = overrides;
  Loaded l{load_graph_text(yaml, "g.yaml", registry, options, VISATEC_SOURCE_DIR "/tests/engine/data"), {}};
  l.text = format_diagnostics(l.result.diagnostics);
  return l;
}

const char* kBlurGraph = R"(nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur: {type: image.GaussianBlur, params: {sigma: SIGMA}, inputs: {image: read.image}}
)";

std::string blur_with(const std::string& sigma) {
  std::string g = kBlurGraph;
  return g.replace(g.find("SIGMA"), 5, sigma);
}

}  // namespace

TEST_CASE("a float parameter that overflows a double is a diagnostic, not a crash") {
  auto l = load(blur_with("1e999"));
  REQUIRE_FALSE(l.result.ok());
  CHECK(l.text == "g.yaml:3:52: error: node 'blur': parameter 'sigma' expects float, got '1e999' (out of range)\n");
  // Underflow is just a small number (then out of sigma's range).
  CHECK(load(blur_with("1e-999")).text.find("outside its range") != std::string::npos);
}

TEST_CASE("a graph parameter that overflows is reported where it is declared") {
  auto l = load("params: {s: 1e999, big: 123456789012345678901234567890}\nnodes:\n  read: {type: image.Read, params: "
                "{path: x.png}}\n");
  REQUIRE(l.result.diagnostics.size() == 2);
  CHECK(format_diagnostic(l.result.diagnostics[0]) == "g.yaml:1:13: error: graph parameter 's': the number 1e999 is out of range");
  CHECK(format_diagnostic(l.result.diagnostics[1]) ==
        "g.yaml:1:25: error: graph parameter 'big': the whole number 123456789012345678901234567890 does not fit 64 bits");
  // The same through --set, and in a list.
  auto set = load("params: {s: 1.0}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n", {"s=1e999"});
  CHECK(set.text.find("--set 's': cannot read value '1e999'") != std::string::npos);
  auto list = load("params: {l: [1, 2e400]}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  CHECK(list.text.find("the number 2e400 is out of range") != std::string::npos);
}

TEST_CASE("a run setting too large for 64 bits, or beyond its bound, is a diagnostic") {
  auto huge = load("run: {max_ticks: 99999999999999999999}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  CHECK(huge.text == "g.yaml:1:18: error: run setting 'max_ticks' must be a whole number that fits 64 bits\n");
  // 5000000000 threads used to wrap to a negative int and be accepted.
  auto threads = load("run: {threads: 5000000000, max_in_flight: 2000000000}\nnodes:\n  read: {type: image.Read, params: "
                      "{path: x.png}}\n");
  REQUIRE(threads.result.diagnostics.size() == 2);
  CHECK(threads.result.diagnostics[0].message == "run setting 'threads' must be at most 1024");
  CHECK(threads.result.diagnostics[1].message == "run setting 'max_in_flight' must be at most 1048576");
}

TEST_CASE("whole numbers are decimal: a leading zero is not octal") {
  // yaml-cpp's own conversion read 010 as 8 and threw on 08.
  auto l = load("run: {max_ticks: 010, threads: 08}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  REQUIRE(l.result.ok());
  CHECK(*l.result.graph->run().max_ticks == 10);
  CHECK(*l.result.graph->run().threads == 8);
  auto p = load("params: {n: 010, f: +2.5, e: 1E3, inf: .inf}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  REQUIRE(p.result.ok());
  CHECK(std::get<std::int64_t>(p.result.graph->params().at("n")) == 10);
  CHECK(std::get<double>(p.result.graph->params().at("f")) == Approx(2.5));
  CHECK(std::get<double>(p.result.graph->params().at("e")) == Approx(1000));
  CHECK(std::isinf(std::get<double>(p.result.graph->params().at("inf"))));
}

TEST_CASE("a substituted value that is not YAML is a type mismatch, not a crash") {
  auto l = load("params: {s: \"[1,\"}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n"
                "  blur: {type: image.GaussianBlur, params: {sigma: \"${s}\"}, inputs: {image: read.image}}\n");
  CHECK(l.text == "g.yaml:4:52: error: node 'blur': parameter 'sigma' expects float, got string \"[1,\"\n");
}

TEST_CASE("a very long scalar does not overflow the stack") {
  // std::regex recursed once per character: 200000 digits was a segfault.
  auto l = load(blur_with(std::string(200000, '1')));
  REQUIRE(l.result.diagnostics.size() == 1);
  CHECK(l.result.diagnostics[0].message.find("(out of range)") != std::string::npos);
  CHECK(l.result.diagnostics[0].message.size() < 200);  // the value is cut in the message
  auto text = load("params: {p: x}\nnodes:\n  read: {type: image.Read, params: {path: \"" + std::string(200000, '$') +
                   "${p}" + std::string(100000, '{') + "\"}}\n");
  // Substituted whole, then refused only because no such file exists.
  REQUIRE(text.result.diagnostics.size() == 1);
  CHECK(text.result.diagnostics[0].message.find("parameter 'path': no images match") != std::string::npos);
}

TEST_CASE("a plugin path too long for the file system is a diagnostic, not a crash") {
  auto l = load("plugins: [" + std::string(5000, 'a') + "]\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  REQUIRE(l.result.diagnostics.size() == 1);
  CHECK(l.text.rfind("g.yaml:1:11: error: plugin file 'aaa", 0) == 0);
}

TEST_CASE("a key given twice is reported, not silently dropped") {
  auto nodes = load("nodes:\n  read: {type: image.Read, params: {path: x.png}}\nnodes:\n  other: {type: image.Nope}\n");
  REQUIRE(nodes.result.diagnostics.size() == 1);
  CHECK(format_diagnostic(nodes.result.diagnostics[0]) ==
        "g.yaml:3:1: error: top-level key 'nodes' is given twice\n  note: first given at g.yaml:1:1");
  auto param = load("nodes:\n  read: {type: image.Read, params: {path: x.png, path: y.png}}\n");
  CHECK(param.text.rfind("g.yaml:2:50: error: node 'read': parameter 'path' is given twice", 0) == 0);
  auto type = load("nodes:\n  read: {type: image.Read, type: image.Write, params: {path: x.png}}\n");
  CHECK(type.text.rfind("g.yaml:2:28: error: node 'read': key 'type' is given twice", 0) == 0);
  auto run = load("run: {threads: 1, threads: 4}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  CHECK(run.text.rfind("g.yaml:1:19: error: run setting 'threads' is given twice", 0) == 0);
}

TEST_CASE("an empty value is reported at its key, not at the next line") {
  auto l = load(R"(graph:
nodes:
  read: {type: image.Read, params: {path: x.png}}
  blur:
    type: image.GaussianBlur
    params:
      sigma:
    inputs:
      image:

run:
  threads:
)");
  REQUIRE(l.result.diagnostics.size() == 5);
  CHECK(format_diagnostic(l.result.diagnostics[0]) == "g.yaml:1:1: error: 'graph' (the graph's name) must be a scalar, not nothing");
  CHECK(format_diagnostic(l.result.diagnostics[1]) == "g.yaml:12:3: error: run setting 'threads' must be a whole number");
  CHECK(format_diagnostic(l.result.diagnostics[2]) == "g.yaml:7:7: error: node 'blur': parameter 'sigma' expects float, got nothing");
  CHECK(format_diagnostic(l.result.diagnostics[3]) ==
        "g.yaml:9:7: error: input 'blur.image' must name an output as NODE.PORT, not nothing");
  auto empty_nodes = load("nodes:\n\nrun: {threads: 1}\n");
  CHECK(empty_nodes.text.rfind("g.yaml:1:1: error: 'nodes' must be a map", 0) == 0);
}

TEST_CASE("columns count characters, not UTF-8 bytes") {
  auto l = load("graph: bildverarbeitung_ä\nnodes:\n  x: {type: image.Read, params: {path: \"äöü/x.png\", grayscal: true}}\n");
  REQUIRE(l.result.diagnostics.size() == 1);
  CHECK(l.result.diagnostics[0].where.line == 3);
  CHECK(l.result.diagnostics[0].where.column == 53);  // 56 in bytes
  // A byte order mark and CRLF line ends do not shift positions either.
  auto bom = load("\xEF\xBB\xBFnodes:\r\n  y: {type: image.Reed}\r\n");
  REQUIRE(bom.result.diagnostics.size() == 1);
  CHECK(format_diagnostic(bom.result.diagnostics[0]).rfind("g.yaml:2:13: error: node 'y': unknown node type 'image.Reed'", 0) == 0);
}

TEST_CASE("anchors, aliases and merge keys") {
  // An alias reuses a value; a self-referencing anchor is a cycle in the YAML tree.
  auto alias = load("nodes:\n  read: {type: image.Read, params: &p {path: x.png}}\n  again: {type: image.Read, params: *p}\n");
  CHECK(alias.result.ok());
  auto cyclic = load("nodes: &n\n  a: *n\n");
  CHECK_FALSE(cyclic.result.ok());
  auto cyclic_list = load("params: {l: &l [1, *l]}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  CHECK(cyclic_list.text.find("a list may hold only numbers, not a list") != std::string::npos);
  auto merge = load("nodes:\n  read: {<<: {type: image.Read}, params: {path: x.png}}\n");
  CHECK(merge.text.find("YAML merge keys (<<) are not supported") != std::string::npos);
}

TEST_CASE("bools read the same in graph parameters and node parameters") {
  auto l = load("nodes:\n  read: {type: image.Read, params: {path: x.png, grayscale: TRUE}}\n");
  REQUIRE(l.result.ok());
  CHECK(l.result.graph->find_node("read")->params.get_bool("grayscale"));
  // !!str keeps a number as text, as quotes do.
  auto s = load("params: {n: !!str 5}\nnodes:\n  read: {type: image.Read, params: {path: x.png}}\n");
  REQUIRE(s.result.ok());
  CHECK(std::get<std::string>(s.result.graph->params().at("n")) == "5");
}

TEST_CASE("a node reading its own output needs a feedback edge, with one it is accepted") {
  Registry registry;
  register_builtin_nodes(registry);
  registry.load_plugin(VISATEC_TEST_PLUGIN);
  const std::string self = R"(nodes:
  c: {type: test.Counter}
  acc:
    type: test.Add
    inputs:
      value: c.value
      other: {from: acc.value, feedback: true, seed: 0}
)";
  CHECK(load_graph_text(self, "g.yaml", registry).ok());
  std::string no_seed = self;
  no_seed.replace(no_seed.find(", seed: 0"), 9, "");
  auto r = load_graph_text(no_seed, "g.yaml", registry);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(r.diagnostics[0].message.find("has no 'seed:'") != std::string::npos);
  auto seed_null = load_graph_text(self.substr(0, self.find("seed: 0")) + "seed: }\n", "g.yaml", registry);
  REQUIRE_FALSE(seed_null.ok());
  CHECK(seed_null.diagnostics[0].where.line == 7);
}

TEST_CASE("a long-form edge shared through a YAML alias keeps its feedback flag for every user") {
  // The loader used to assign `ref = ref["from"]`, which with yaml-cpp's
  // reference semantics rewrote the shared map into its `from` scalar: the
  // second user read a plain edge and the graph was rejected as a cycle.
  Registry registry;
  register_builtin_nodes(registry);
  registry.load_plugin(VISATEC_TEST_PLUGIN);
  auto r = load_graph_text(R"(nodes:
  c: {type: test.Counter}
  a:
    type: test.Add
    inputs: {value: c.value, other: &fb {from: b.value, feedback: true, seed: 0}}
  b:
    type: test.Add
    inputs: {value: a.value, other: *fb}
)",
                           "g.yaml", registry);
  INFO(format_diagnostics(r.diagnostics));
  REQUIRE(r.ok());
  int feedback_edges = 0;
  for (const auto& e : r.graph->edges())
    if (e.feedback) {
      ++feedback_edges;
      CHECK(r.graph->node(e.from.node).id == "b");
      CHECK(e.seed.get<double>() == 0.0);
    }
  CHECK(feedback_edges == 2);
}

TEST_CASE("a chain of 20000 nodes loads, is checked for cycles and runs") {
  // The cycle check recursed once per node (a stack overflow at 20000), and
  // two checks scanned every edge for every node.
  Registry registry;
  registry.load_plugin(VISATEC_TEST_PLUGIN);
  std::string yaml = "nodes:\n  n0: {type: test.Counter, params: {count: 2}}\n";
  constexpr int kNodes = 20000;
  for (int i = 1; i < kNodes; ++i)
    yaml += "  n" + std::to_string(i) + ": {type: test.Add, inputs: {value: n" + std::to_string(i - 1) + ".value}}\n";
  LoadResult ok = load_graph_text(yaml, "chain.yaml", registry);
  REQUIRE(ok.ok());
  CHECK(ok.graph->edges().size() == std::size_t(kNodes - 1));
  RunOptions options;
  options.threads = 2;
  RunReport report = run_graph(*ok.graph, options);
  CHECK(report.ok);
  CHECK(report.ticks == 2);
  // Closing the chain into a loop is found and printed from where it closes.
  LoadResult cycle = load_graph_text(yaml + "  tail: {type: test.Add, inputs: {value: n" + std::to_string(kNodes - 1) +
                                         ".value, other: tail.value}}\n",
                                     "chain.yaml", registry);
  REQUIRE(cycle.diagnostics.size() == 1);
  CHECK(cycle.diagnostics[0].message == "cycle without a feedback edge: tail.value -> tail.other");
}
