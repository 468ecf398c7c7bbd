// What `visatec validate` accepts must open: every shipped pipeline and every
// graph of the valid corpus is loaded, then each of its nodes is made and
// opened (and closed) without running a tick. A configuration error that only
// open() noticed would fail here; validate must report it at its line instead.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

namespace fs = std::filesystem;
using namespace visatec;

namespace {

std::vector<fs::path> graphs_in(const fs::path& folder) {
  std::vector<fs::path> files;
  if (!fs::exists(folder)) return files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("every pipeline and every valid test graph opens once validate accepts it") {
  const fs::path source(VISATEC_SOURCE_DIR);
  std::vector<fs::path> files = graphs_in(source / "pipelines");
  const auto valid = graphs_in(source / "tests/graphs/valid");
  files.insert(files.end(), valid.begin(), valid.end());
  REQUIRE(files.size() >= 3);
  std::set<std::string> opened_types;
  for (const auto& file : files) {
    INFO(file.string());
    Registry registry;
    register_builtin_nodes(registry);
    // A graph whose prepare steps have not run yet (the demonstrator before its
    // knowledge base is trained) is checked as `visatec validate` checks it:
    // its structure now, its options after the steps.
    LoadOptions structure;
    structure.structure_only = true;
    LoadResult shape = load_graph_file(file, registry, structure);
    INFO(format_diagnostics(shape.diagnostics));
    REQUIRE(shape.ok());
    if (std::any_of(shape.graph->prepare().begin(), shape.graph->prepare().end(),
                    [](const PrepareStep& step) { return step.pending(); }))
      continue;
    LoadResult loaded = load_graph_file(file, registry);
    INFO(format_diagnostics(loaded.diagnostics));
    REQUIRE(loaded.ok());
    const GraphDefinition& graph = *loaded.graph;
    for (const auto& node : graph.nodes()) {
      INFO("node '" << node.id << "' (" << node.spec->type() << ")");
      std::unique_ptr<Node> instance = node.spec->make()();
      REQUIRE(instance);
      CHECK_NOTHROW(instance->open(OpenContext(*node.spec, node.id, node.params, graph.directory())));
      CHECK_NOTHROW(instance->close());
      opened_types.insert(node.spec->type());
    }
  }
  // Together they open every built-in node type.
  Registry builtin;
  register_builtin_nodes(builtin);
  for (const NodeSpec* spec : builtin.nodes()) {
    INFO("no pipeline or valid test graph uses " << spec->type());
    CHECK(opened_types.count(spec->type()) == 1);
  }
}
