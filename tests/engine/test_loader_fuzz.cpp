// A deterministic fuzz pass over the loader: the valid example pipeline and the
// broken corpus, mutated with YAML-ish tokens, must only ever produce a graph
// or FILE:LINE:COL diagnostics - no exception, no crash.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "visatec/engine/graph_loader.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

namespace fs = std::filesystem;
using namespace visatec;

namespace {

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<std::string> kTokens{
    "{", "}", "[", "]", ":", ": ", ", ", "- ", "\n", "\n  ", "  ", "\t", "#", "&a ", "*a", "&b [*b]", "${", "}",
    "${input}", "${nope}", "\"", "'", "~", "null", "!!str ", "!!int ", "? ", "<<: *a", "1e999", "-1e999", ".nan",
    ".inf", "99999999999999999999", "-9223372036854775808", "0x1F", "010", "08", "+", "-", ".", "true", "FALSE",
    "\xff", "\xc3\xa4", "\xEF\xBB\xBF", "%YAML 1.2\n---\n", "---\n", "...\n", "feedback: true", "seed: ", "from: ",
    "read.image", "blur.image", "inputs: ", "params: ", "type: ", "image.Read", "test.Add", "nodes:", "run:",
    "plugins: [", "max_in_flight: ", "threads: 0", "max_ticks: -1", "|\n  ", ">\n  ", "\\", "\"\\x00\"", "\r\n"};

std::string mutate(std::string text, std::mt19937& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? std::size_t(0) : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int edits = 1 + int(pick(4));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(text.size() + 1);
    switch (pick(6)) {
      case 0: text.insert(at, kTokens[pick(kTokens.size())]); break;  // insert a token
      case 1: text.erase(at, 1 + pick(12)); break;                     // delete a run
      case 2:
        if (at < text.size()) text[at] = char(pick(256));              // flip a byte
        break;
      case 3: {  // repeat a line
        const std::size_t begin = text.rfind('\n', at == 0 ? 0 : at - 1), end = text.find('\n', at);
        const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
        text.insert(b, text.substr(b, (end == std::string::npos ? text.size() : end + 1) - b));
        break;
      }
      case 4: {  // swap a token for what follows it
        const std::size_t len = pick(8);
        if (at + len <= text.size()) text.replace(at, len, kTokens[pick(kTokens.size())]);
        break;
      }
      default: text.resize(at); break;  // truncate
    }
  }
  return text;
}

bool well_formed(const Diagnostic& d, const std::string& file) {
  const std::string text = format_diagnostic(d);
  return d.where.file == file && d.where.line >= 1 && d.where.column >= 1 && !d.message.empty() &&
         text.rfind(file + ":" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": error: ", 0) == 0;
}

}  // namespace

TEST_CASE("2000 mutated graphs load or give diagnostics, never throw") {
  Registry registry;
  register_builtin_nodes(registry);
  registry.load_plugin(VISATEC_TEST_PLUGIN);
  std::vector<std::string> seeds{read_file(fs::path(VISATEC_SOURCE_DIR) / "pipelines/example_edges.yaml")};
  for (const auto& entry : fs::directory_iterator(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/broken"))
    if (entry.path().extension() == ".yaml") seeds.push_back(read_file(entry.path()));
  std::sort(seeds.begin() + 1, seeds.end());
  REQUIRE(seeds.size() > 30);
  // The graphs' directory holds only the images the seeds read (x.png, images/*.*):
  // mutated plugin paths find nothing to dlopen.
  const fs::path base = fs::path(VISATEC_SOURCE_DIR) / "tests/engine/data";
  const std::vector<std::string> override_seeds{"sigma=3", "blur.sigma=2", "input=x", "=", ".=", "a.b.c=[1,", "sigma=1e999"};

  std::mt19937 rng(20261214);
  int loaded = 0, rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string& seed = seeds[std::size_t(i) % seeds.size()];
    const std::string text = mutate(seed, rng);
    LoadOptions options;
    if (i % 7 == 0) options.overrides = {mutate(override_seeds[std::size_t(i / 7) % override_seeds.size()], rng)};
    LoadResult r;
    try {
      r = load_graph_text(text, "fuzz.yaml", registry, options, base);
    } catch (const std::exception& e) {
      FAIL("mutation " << i << " threw " << e.what() << "\n----\n" << text);
    } catch (...) {
      FAIL("mutation " << i << " threw a non-std exception\n----\n" << text);
    }
    if (r.ok()) {
      ++loaded;
      continue;
    }
    ++rejected;
    for (const auto& d : r.diagnostics)
      if (!well_formed(d, "fuzz.yaml")) FAIL("mutation " << i << ": malformed diagnostic " << format_diagnostic(d));
  }
  // Both outcomes occur: the mutations neither always break nor never break the graph.
  CHECK(loaded > 5);
  CHECK(rejected > 1000);
}
