// Every broken graph under tests/graphs/broken names its expected diagnostic in
// its first lines: `# expect: LINE:COL: MESSAGE` (and `# args: ...` for
// command-line arguments). `visatec validate` must exit 2 and print exactly
// that place.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/process_helpers.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

namespace fs = std::filesystem;
using namespace visatec;

namespace {

struct Expectation {
  std::string location;  // LINE:COL
  std::string message;
  std::vector<std::string> args;
};

Expectation read_expectation(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  Expectation e;
  static const std::regex expect(R"(^# expect: ([0-9]+:[0-9]+): (.*)$)");
  for (int i = 0; i < 3 && std::getline(in, line); ++i) {
    std::smatch m;
    if (std::regex_match(line, m, expect)) {
      e.location = m[1];
      e.message = m[2];
    } else if (line.rfind("# args: ", 0) == 0) {
      std::istringstream words(line.substr(8));
      std::string w;
      while (words >> w) {
        auto at = w.find("@TEST_PLUGIN@");
        if (at != std::string::npos) w.replace(at, 13, VISATEC_TEST_PLUGIN);
        at = w.find("@COLLISION_PLUGIN@");
        if (at != std::string::npos) w.replace(at, 18, VISATEC_COLLISION_PLUGIN);
        e.args.push_back(w);
      }
    }
  }
  return e;
}

std::vector<fs::path> broken_graphs() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/broken"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("the broken-graph corpus covers at least 60 error classes") { CHECK(broken_graphs().size() >= 60); }

TEST_CASE("every broken graph exits 2 with its FILE:LINE:COL diagnostic") {
  for (const auto& file : broken_graphs()) {
    const Expectation e = read_expectation(file);
    INFO(file.filename().string());
    REQUIRE(!e.location.empty());
    std::vector<std::string> argv{VISATEC_CLI, "validate", file.string()};
    argv.insert(argv.end(), e.args.begin(), e.args.end());
    const auto result = test::run_process(argv);
    INFO(result.output);
    CHECK(result.exit_code == 2);
    const std::string expected = file.string() + ":" + e.location + ": error: ";
    const auto at = result.output.find(expected);
    REQUIRE(at != std::string::npos);
    CHECK(result.output.find(e.message, at) != std::string::npos);
  }
}

TEST_CASE("the loader reports all problems of a graph, not just the first") {
  Registry registry;
  register_builtin_nodes(registry);
  const std::string yaml = R"(graph: many
nodes:
  read: {type: image.Read, params: {path: x.png, grayscal: true}}
  blur:
    type: image.GaussianBlur
    params: {sigma: -3}
  mask:
    type: image.Maskk
)";
  LoadResult r = load_graph_text(yaml, "many.yaml", registry);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.diagnostics.size() == 4);
  CHECK(format_diagnostic(r.diagnostics[0]).rfind("many.yaml:3:50: error: node 'read' (image.Read) has no parameter "
                                                  "'grayscal'; did you mean 'grayscale'?",
                                                  0) == 0);
  CHECK(r.diagnostics[1].where.line == 6);
  CHECK(r.diagnostics[2].message.find("unknown node type 'image.Maskk'") != std::string::npos);
  CHECK(r.diagnostics[3].message.find("required input 'image' (image) is not connected") != std::string::npos);
}

TEST_CASE("graph parameters substitute typed values and --set overrides them") {
  Registry registry;
  register_builtin_nodes(registry);
  const std::string yaml = R"(graph: params
params: {sigma: 2, name: out, gray: true}
nodes:
  read: {type: image.Read, params: {path: "images/${name}_*.png", grayscale: "${gray}"}}
  blur:
    type: image.GaussianBlur
    params: {sigma: "${sigma}"}
    inputs: {image: read.image}
)";
  LoadOptions options;
  options.overrides = {"sigma=3.5", "name=frames", "read.grayscale=false"};
  // tests/engine/data holds images/frames_0.png for the substituted glob.
  LoadResult r = load_graph_text(yaml, "params.yaml", registry, options, VISATEC_SOURCE_DIR "/tests/engine/data");
  INFO(format_diagnostics(r.diagnostics));
  REQUIRE(r.ok());
  const auto& read = *r.graph->find_node("read");
  CHECK(read.params.get_string("path") == "images/frames_*.png");
  CHECK(read.params.get_bool("grayscale") == false);
  CHECK(r.graph->find_node("blur")->params.get_float("sigma") == Approx(3.5));
}

TEST_CASE("a missing graph file is one clear error") {
  Registry registry;
  LoadResult r = load_graph_file("/nonexistent/graph.yaml", registry);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(format_diagnostic(r.diagnostics[0]) == "/nonexistent/graph.yaml:1:1: error: graph file does not exist");
}
