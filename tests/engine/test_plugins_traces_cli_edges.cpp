// Edge cases around the engine core: plugin loading that fails
// half-way, traces with free-text graph names, the HTML viewer's template,
// and the CLI's dot output and option bounds.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "support/process_helpers.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/trace.hpp"
#include "visatec/tools/trace_html.hpp"

namespace fs = std::filesystem;
using namespace visatec;
using visatec::tools::render_trace_html;

namespace {
std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}
}  // namespace

TEST_CASE("a plugin that fails half-way leaves nothing of itself in the registry") {
  {
    Registry registry;
    const std::size_t nodes_before = registry.nodes().size(), types_before = registry.types().size();
    CHECK_THROWS_WITH(registry.load_plugin(VISATEC_REVIEW_FAILING_PLUGIN), Catch::Contains("failed to register") &&
                                                                               Catch::Contains("registered twice"));
    // Its node type and value type were code in the library, which is closed now.
    CHECK(registry.find_node("review_failing.First") == nullptr);
    CHECK(registry.find_type("review_failing_token") == nullptr);
    CHECK(registry.nodes().size() == nodes_before);
    CHECK(registry.types().size() == types_before);
    CHECK(registry.plugins().empty());
    // A second try fails the same way.
    CHECK_THROWS_AS(registry.load_plugin(VISATEC_REVIEW_FAILING_PLUGIN), RegistryError);
  }  // ~Registry used to call into the unloaded library here
  SUCCEED("the registry was destroyed cleanly");
}

TEST_CASE("a trace whose graph name is not valid UTF-8 is still written") {
  const auto file = fs::temp_directory_path() / "visatec_review_utf8_trace.json";
  Trace t;
  t.graph_name = "bad \xff\xfe name";
  t.nodes = {"a"};
  t.events.push_back({"a", "T\xff", 0, 0, 10.0, 5.0});
  REQUIRE_NOTHROW(write_trace(t, file));
  Trace back = read_trace(file);
  CHECK(back.graph_name == "bad \xEF\xBF\xBD\xEF\xBF\xBD name");  // each bad byte became U+FFFD
  REQUIRE(back.events.size() == 1);
  CHECK(back.events[0].duration_us == Approx(5.0));
  CHECK_NOTHROW(render_trace_html(back, summarize_trace(back)));
  t.graph_name = "x\xff";
  CHECK_NOTHROW(render_trace_html(t, summarize_trace(t)));
  fs::remove(file);
}

TEST_CASE("the HTML viewer substitutes its template once") {
  Trace t;
  t.graph_name = "@DATA@ & @TITLE@";
  t.nodes = {"n"};
  t.events.push_back({"n", "@TITLE@", 0, 0, 0.0, 1.0});
  const std::string page = render_trace_html(t, summarize_trace(t));
  CHECK(count(page, "<title>visatec trace: @DATA@ &amp; @TITLE@</title>") == 1);
  CHECK(count(page, "\"cat\":\"@TITLE@\"") == 1);  // the data keep their text too
  CHECK(count(page, "\"events\":[") == 1);          // the payload is in the page once
}

TEST_CASE("visatec graph quotes graph names in dot, and run bounds --threads") {
  const auto file = fs::temp_directory_path() / "visatec_review_graph.yaml";
  std::ofstream(file) << "graph: 'say \"hi\" \\ there'\nnodes:\n  c: {type: test.Counter}\n";
  auto dot = test::run_process({VISATEC_CLI, "graph", file.string(), "--plugin", VISATEC_TEST_PLUGIN});
  INFO(dot.output);
  CHECK(dot.exit_code == 0);
  CHECK(dot.output.find("digraph \"say \\\"hi\\\" \\\\ there\" {") != std::string::npos);
  auto threads = test::run_process({VISATEC_CLI, "run", file.string(), "--plugin", VISATEC_TEST_PLUGIN, "--threads",
                                    "5000000000", "--max-ticks", "1"});
  CHECK(threads.exit_code == 2);
  fs::remove(file);
}

TEST_CASE("the critical path of a 50000-node chain is found without recursion") {
  Trace t;
  constexpr int kNodes = 50000;
  for (int i = 0; i < kNodes; ++i) {
    const std::string id = "n" + std::to_string(i);
    t.nodes.push_back(id);
    t.events.push_back({id, "T", 0, 0, double(i), 1000.0});
    if (i > 0) t.edges.push_back({"n" + std::to_string(i - 1), id, false});
  }
  t.edges.push_back({"n7", "n3", true});  // feedback edges are not part of the path
  TraceSummary s = summarize_trace(t);
  REQUIRE(s.critical_path.size() == std::size_t(kNodes));
  CHECK(s.critical_path.front() == "n0");
  CHECK(s.critical_path.back() == "n" + std::to_string(kNodes - 1));
  CHECK(s.critical_path_ms == Approx(double(kNodes)));
  // A malformed trace with a cycle of ordinary edges is cut, not looped on.
  Trace c;
  c.events = {{"a", "T", 0, 0, 0, 1000}, {"b", "T", 0, 0, 0, 2000}};
  c.edges = {{"a", "b", false}, {"b", "a", false}};
  TraceSummary cs = summarize_trace(c);
  CHECK(cs.critical_path == std::vector<std::string>{"a", "b"});
  CHECK(cs.critical_path_ms == Approx(3.0));
}
