// Fuzz target: a graph file through the path `visatec validate` takes - its
// structure first, then the full check with every option (the full check is
// structure only while prepare steps are pending, as in validate) - with the
// built-in node types registered in-process and plugins and Python nodes off
// (an input that could name a shared library or a Python file is skipped).
// Every diagnostic must be FILE:LINE:COL with a message; nothing may throw.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visatec;

// The graphs' folder: a copy of what the project's valid and broken graphs
// and pipelines read (data/, images/, x.png, the POV-Ray scenes two and three
// folders up), so that nothing a mutated graph names lies in the checkout.
const fs::path& base_folder() {
  static const fs::path folder = [] {
    const fs::path scratch = fuzz::scratch_folder();
    const fs::path base = scratch / "tests/graphs/valid";
    const fs::path source(VISATEC_SOURCE_DIR);
    const auto options = fs::copy_options::recursive | fs::copy_options::overwrite_existing;
    fs::create_directories(base / "data");
    fs::copy(source / "tests/graphs/valid/data", base / "data", options);
    fs::copy(source / "tests/graphs/broken/data", base / "data", options);
    fs::copy(source / "tests/engine/data", base, options);
    fs::copy(source / "pipelines/images", base / "images", options);
    for (const fs::path scenes : {scratch / "sim/scenes", scratch / "tests/graphs/sim/scenes"}) {
      fs::create_directories(scenes);
      fs::copy(source / "sim/scenes", scenes, options);
    }
    return base;
  }();
  return folder;
}

Registry& registry() {
  static Registry* r = [] {
    auto* out = new Registry;
    register_builtin_nodes(*out);
    return out;
  }();
  return *r;
}

void check_diagnostics(const LoadResult& result) {
  for (const Diagnostic& d : result.diagnostics) {
    const std::string text = format_diagnostic(d);
    if (d.where.file != "fuzz.yaml" || d.where.line < 1 || d.where.column < 1 || d.message.empty() ||
        text.rfind("fuzz.yaml:" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": ", 0) != 0) {
      std::fprintf(stderr, "fuzz: malformed diagnostic: %s\n", text.c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Plugins and Python node files off: an input naming a system's .so or .py would run its code.
  if (text.find(".so") != std::string::npos || text.find(".py") != std::string::npos) return 0;
  const fs::path& base = base_folder();
  LoadOptions structure;
  structure.structure_only = true;
  const LoadResult first = load_graph_text(text, "fuzz.yaml", registry(), structure, base);
  check_diagnostics(first);
  bool pending = false;
  if (first.ok())
    for (const PrepareStep& step : first.graph->prepare()) pending = pending || step.pending();
  LoadOptions full;
  full.structure_only = pending;
  check_diagnostics(load_graph_text(text, "fuzz.yaml", registry(), full, base));
  return 0;
}
