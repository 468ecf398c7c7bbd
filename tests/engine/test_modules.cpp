// Modules and their manifests: the node areas build as modules whose manifests
// hold the same contracts as the in-process registration; the registry knows
// node types from manifests without loading anything, and loads a module on
// first need only; plugins without a manifest load as before; broken manifests
// are one clear error naming the file.
#include <catch2/catch.hpp>

#include <cctype>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "support/scratch_files.hpp"
#include "support/process_helpers.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace visatec;

namespace {

const fs::path kModules = VISATEC_MODULE_DIR;
const char* const kAreas[] = {"image", "features", "camera", "calib", "robot", "pose", "servo", "classify", "knowledge", "silhouette"};

fs::path scratch(const std::string& name) { return visatec::test::scratch_folder("modules/" + name); }

using visatec::test::write_file;

using visatec::test::read_file;

// The contracts without the "module" each comes from.
json contracts(const std::string& nodes_json) {
  json j = json::parse(nodes_json);
  for (auto& n : j) n.erase("module");
  return j;
}

// Runs the CLI with the dynamic loader reporting every library it opens to a
// file (not to stderr, where it would mix with the output).
struct TracedRun {
  visatec::ProcessResult result;
  std::string libraries;  // the loader's report
};
TracedRun run_traced(const std::vector<std::string>& argv) {
  static int runs = 0;
  // ctest runs each test case in a process of its own, in parallel: the pid keeps their folders apart.
  const fs::path dir = scratch("ld_debug_" + std::to_string(::getpid()) + "_" + std::to_string(++runs));
  ::setenv("LD_DEBUG", "files", 1);
  ::setenv("LD_DEBUG_OUTPUT", (dir / "ld").c_str(), 1);
  TracedRun run{test::run_process(argv), {}};
  ::unsetenv("LD_DEBUG");
  ::unsetenv("LD_DEBUG_OUTPUT");
  for (const auto& e : fs::directory_iterator(dir)) run.libraries += read_file(e.path());
  return run;
}

// The visatec modules a traced run opened (their file names).
std::set<std::string> opened_modules(const std::string& trace) {
  std::set<std::string> out;
  static const std::regex opened(R"(file=(\S*/lib/visatec/modules/(\w+)\.so) \[0\];  dynamically loaded)");
  for (std::sregex_iterator it(trace.begin(), trace.end(), opened), end; it != end; ++it) out.insert((*it)[2]);
  return out;
}

struct LoadCounter {
  std::vector<fs::path> loaded;
  explicit LoadCounter(Registry& r) {
    r.on_library_loaded([this](const fs::path& p) { loaded.push_back(p); });
  }
};

}  // namespace

TEST_CASE("every node area builds as a module whose manifest equals its in-process contracts") {
  for (const char* area : kAreas) {
    INFO(area);
    CHECK(fs::is_regular_file(kModules / (std::string(area) + ".so")));
    CHECK(fs::is_regular_file(kModules / (std::string(area) + ".json")));
  }
  Registry in_process;
  register_builtin_nodes(in_process);
  Registry from_manifests;
  LoadCounter counter(from_manifests);
  from_manifests.add_module_directory(kModules);
  CHECK(counter.loaded.empty());
  CHECK(from_manifests.plugins().empty());

  const json expected = contracts(node_types_json(in_process, in_process.nodes()));
  const json got = contracts(node_types_json(from_manifests, from_manifests.nodes()));
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO(expected[i]["type"]);
    CHECK(got[i] == expected[i]);
  }
  REQUIRE(in_process.types().size() == from_manifests.types().size());
  for (const TypeInfo* t : in_process.types()) {
    INFO(t->name);
    const TypeInfo* m = from_manifests.find_type(t->name);
    REQUIRE(m);
    CHECK(m->doc == t->doc);
    CHECK(m->cpp_type == t->cpp_type);
    CHECK(bool(m->from_literal) == bool(t->from_literal));
  }
  // Each node type names the module it comes from.
  CHECK(from_manifests.module_of("image.GaussianBlur") == fs::weakly_canonical(kModules / "image.so"));
  CHECK(from_manifests.module_of("pose.Moments2D") == fs::weakly_canonical(kModules / "pose.so"));
  CHECK(in_process.module_of("pose.Moments2D").empty());
  CHECK(counter.loaded.empty());
}

// TypeName -> type_name, the node file's stem ("Moments2D" -> "moments_2d").
std::string snake_case(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool upper = std::isupper(static_cast<unsigned char>(c));
    const bool digit = std::isdigit(static_cast<unsigned char>(c));
    const bool after_lower = i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]));
    const bool after_letter = i > 0 && std::isalpha(static_cast<unsigned char>(name[i - 1]));
    if (i > 0 && ((upper && after_lower) || (digit && after_letter)))  // "2D" stays one word
      out += '_';
    out += char(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

TEST_CASE("every built-in node type follows the naming rule: module, node file, header, snake_case names") {
  CHECK(snake_case("Moments2D") == "moments_2d");
  CHECK(snake_case("SceneTensor2D") == "scene_tensor_2d");
  CHECK(snake_case("KeypointsWriteJson") == "keypoints_write_json");
  Registry registry;
  registry.add_module_directory(kModules);
  const fs::path nodes = fs::path(VISATEC_SOURCE_DIR) / "nodes";
  const std::regex snake("[a-z][a-z0-9]*(_[a-z0-9]+)*");
  const json types = json::parse(node_types_json(registry, registry.nodes()));
  REQUIRE(types.size() > 20);
  for (const auto& t : types) {
    const std::string type = t["type"];
    INFO(type);
    const auto dot = type.find('.');
    REQUIRE(dot != std::string::npos);
    const std::string area = type.substr(0, dot);
    CHECK(registry.module_of(type) == fs::weakly_canonical(kModules / (area + ".so")));
    CHECK(fs::is_regular_file(nodes / area / "src" / (snake_case(type.substr(dot + 1)) + "_node.cpp")));
    CHECK(fs::is_regular_file(nodes / area / "src" / ("register_" + area + "_nodes.cpp")));
    CHECK(fs::is_regular_file(nodes / area / "include" / "visatec" / area / (area + "_nodes.hpp")));
    for (const char* group : {"inputs", "outputs", "params"})
      for (const auto& item : t[group]) {
        INFO(group << " " << item["name"]);
        CHECK(std::regex_match(item["name"].get<std::string>(), snake));
      }
  }
}

TEST_CASE("visatec nodes --json reads the manifests: the same contracts as in-process, loading no module") {
  Registry in_process;
  register_builtin_nodes(in_process);
  auto [r, libraries] = run_traced({VISATEC_CLI, "nodes", "--json"});
  REQUIRE(r.exit_code == 0);
  CHECK(contracts(r.output) == contracts(node_types_json(in_process, in_process.nodes())));
  bool named = false;
  for (const auto& n : json::parse(r.output))
    if (n["type"] == "pose.Moments2D") named = n["module"].get<std::string>().ends_with("/lib/visatec/modules/pose.so");
  CHECK(named);
  REQUIRE(libraries.find("libvisatec_engine") != std::string::npos);  // the report works
  CHECK(opened_modules(libraries).empty());
  CHECK(libraries.find("libopencv_imgcodecs") == std::string::npos);
}

TEST_CASE("graph loads no module; validate loads only those whose node types check their options in code") {
  const std::string pipeline = std::string(VISATEC_SOURCE_DIR) + "/pipelines/servo_center.yaml";
  {
    Registry registry;
    LoadCounter counter(registry);
    registry.add_module_directory(kModules);
    LoadOptions structure_only;
    structure_only.structure_only = true;
    LoadResult loaded = load_graph_file(pipeline, registry, structure_only);
    INFO(format_diagnostics(loaded.diagnostics));
    REQUIRE(loaded.ok());
    CHECK(counter.loaded.empty());  // robot.Robot's rules and the robot module's "hold" seed parser not run
    REQUIRE(loaded.graph->structure_only());
    const RunReport refused = run_graph(*loaded.graph, {});
    CHECK_FALSE(refused.ok);
    CHECK(refused.error.find("structure only") != std::string::npos);
  }
  // robot.Robot, camera.Sim and servo.SearchAndCenter have rules written as
  // code; pose.Moments2D and servo.Log declare all their checks.
  Registry registry;
  LoadCounter counter(registry);
  registry.add_module_directory(kModules);
  LoadResult loaded = load_graph_file(pipeline, registry);
  INFO(format_diagnostics(loaded.diagnostics));
  REQUIRE(loaded.ok());
  CHECK(std::set<fs::path>(counter.loaded.begin(), counter.loaded.end()) ==
        std::set<fs::path>{fs::weakly_canonical(kModules / "robot.so"), fs::weakly_canonical(kModules / "camera.so"),
                           fs::weakly_canonical(kModules / "servo.so")});

  const std::map<std::string, std::set<std::string>> expected = {{"validate", {"robot", "camera", "servo"}},
                                                                  {"graph", {}}};
  for (const auto& [command, modules] : expected) {
    INFO(command);
    auto [r, libraries] = run_traced({VISATEC_CLI, command, pipeline});
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK(opened_modules(libraries) == modules);
    // The simulator reads POV-Ray's PPM itself: no image codecs, no video.
    CHECK(libraries.find("libopencv_imgcodecs") == std::string::npos);
    CHECK(libraries.find("libopencv_videoio") == std::string::npos);
  }
}

TEST_CASE("run loads only the modules its graph uses, without image I/O no OpenCV imgcodecs") {
  const fs::path dir = scratch("run");
  const fs::path graph = write_file(dir / "robot.yaml", R"(
plugins: [")" + std::string(VISATEC_TEST_PLUGIN) + R"("]
run: {max_ticks: 3}
nodes:
  count: {type: test.Counter, params: {count: 3}}
  hold: {type: test.Hold, inputs: {value: count.value}}
  robot: {type: robot.Robot, inputs: {command: hold.command}}
)");
  Registry registry;
  LoadCounter counter(registry);
  registry.add_module_directory(kModules);
  LoadResult loaded = load_graph_file(graph, registry);
  INFO(format_diagnostics(loaded.diagnostics));
  REQUIRE(loaded.ok());
  // robot.Robot's rules are code: checking them loaded its module; the test
  // plugin has a manifest too, and its node types check nothing in code.
  REQUIRE(counter.loaded.size() == 1);
  CHECK(counter.loaded[0] == fs::weakly_canonical(kModules / "robot.so"));
  RunReport report = run_graph(*loaded.graph, merge_run_settings(*loaded.graph, {}));
  INFO(report.error);
  REQUIRE(report.ok);
  CHECK(report.ticks == 3);
  REQUIRE(counter.loaded.size() == 2);
  CHECK(counter.loaded[1] == fs::weakly_canonical(VISATEC_TEST_PLUGIN));

  auto [r, libraries] = run_traced({VISATEC_CLI, "run", graph.string()});
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(opened_modules(libraries) == std::set<std::string>{"robot"});
  CHECK(libraries.find("libvisatec_test_nodes") != std::string::npos);
  CHECK(libraries.find("libopencv_imgcodecs") == std::string::npos);
  CHECK(libraries.find("libopencv_videoio") == std::string::npos);
}

TEST_CASE("a graph that reads images loads the image module and imgcodecs") {
  auto [r, libraries] = run_traced({VISATEC_CLI, "run", std::string(VISATEC_SOURCE_DIR) + "/pipelines/example_edges.yaml",
                                    "--set", "output=" + scratch("edges").string()});
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(opened_modules(libraries) == std::set<std::string>{"image"});
  CHECK(libraries.find("libopencv_imgcodecs") != std::string::npos);
}

TEST_CASE("a plugin with a manifest loads on first need, one without loads at once") {
  SECTION("with its manifest beside it") {
    REQUIRE(fs::is_regular_file(manifest_path_for(VISATEC_TEST_PLUGIN)));
    Registry registry;
    registry.load_plugin(VISATEC_TEST_PLUGIN);
    CHECK(registry.plugins().empty());
    const NodeSpec* counter = registry.find_node("test.Counter");
    REQUIRE(counter);
    CHECK(counter->is_deferred());
    auto node = counter->make()();  // the factory loads the plugin
    CHECK(node);
    CHECK(registry.plugins().size() == 1);
    registry.load_plugin(VISATEC_TEST_PLUGIN);  // a no-op
    CHECK(registry.plugins().size() == 1);
  }
  SECTION("without") {
    const fs::path dir = scratch("no_manifest");
    const fs::path copy = dir / "libcopied_test_nodes.so";
    fs::copy_file(VISATEC_TEST_PLUGIN, copy);
    Registry registry;
    registry.load_plugin(copy);
    REQUIRE(registry.plugins().size() == 1);
    const NodeSpec* counter = registry.find_node("test.Counter");
    REQUIRE(counter);
    CHECK_FALSE(counter->is_deferred());
    CHECK(registry.module_of("test.Counter") == fs::weakly_canonical(copy));
    auto r = test::run_process({VISATEC_CLI, "nodes", "test.Spin", "--plugin", copy.string()});
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("milliseconds") != std::string::npos);
  }
}

TEST_CASE("validate checks declared paths from the manifest and loads a module only for code checks") {
  const fs::path dir = scratch("checks");
  write_file(dir / "present.txt", "hello\n");
  auto graph = [&](const std::string& nodes) {
    return "plugins: [\"" + std::string(VISATEC_TEST_PLUGIN) + "\"]\nnodes:\n" + nodes;
  };
  {
    Registry registry;
    LoadCounter counter(registry);
    const NodeSpec* read = nullptr;
    registry.load_plugin(VISATEC_TEST_PLUGIN);
    read = registry.find_node("test.ReadText");
    REQUIRE(read);
    CHECK_FALSE(read->has_code_checks());
    CHECK(read->find_param("path")->existing_path);
    auto r = load_graph_text(graph("  read: {type: test.ReadText, params: {path: missing.txt}}\n"), "g.yaml", registry,
                             {}, dir);
    REQUIRE(r.diagnostics.size() == 1);
    CHECK(r.diagnostics[0].where.line == 3);
    CHECK(r.diagnostics[0].message ==
          "node 'read' (test.ReadText): parameter 'path': '" + (dir / "missing.txt").string() + "' does not exist");
    CHECK(load_graph_text(graph("  read: {type: test.ReadText, params: {path: present.txt}}\n"), "g.yaml", registry, {},
                          dir)
              .ok());
    // An int field's C++ type bounds it, from the manifest too.
    auto wide = load_graph_text(graph("  n: {type: test.Counter}\n  c: {type: test.ClampInt, params: {low: 3000000000}, "
                                      "inputs: {value: n.value}}\n"),
                                "g.yaml", registry, {}, dir);
    REQUIRE(wide.diagnostics.size() == 1);
    CHECK(wide.diagnostics[0].message.find("does not fit its field") != std::string::npos);
    CHECK(counter.loaded.empty());
  }
  {
    Registry registry;
    LoadCounter counter(registry);
    registry.load_plugin(VISATEC_TEST_PLUGIN);
    const NodeSpec* clamp = registry.find_node("test.ClampInt");
    REQUIRE(clamp);
    CHECK(clamp->has_code_checks());
    auto r = load_graph_text(graph("  n: {type: test.Counter}\n  c:\n    type: test.ClampInt\n    params: {low: 5, high: 2}\n"
                                   "    inputs: {value: n.value}\n"),
                             "g.yaml", registry, {}, dir);
    REQUIRE(r.diagnostics.size() == 1);
    CHECK(r.diagnostics[0].where.line == 6);
    CHECK(r.diagnostics[0].message == "node 'c' (test.ClampInt): parameter 'high': must be above low");
    CHECK(counter.loaded.size() == 1);  // the rule is code in the plugin
    CHECK(clamp->options_binding());   // attached in place
  }
}

TEST_CASE("a malformed manifest, or one naming a missing module, is one clear error naming the file") {
  const fs::path dir = scratch("broken");
  const std::string good = read_file(kModules / "pose.json");
  auto expect_error = [&](const fs::path& manifest, const std::string& why) {
    Registry registry;
    const std::size_t before = registry.nodes().size();
    const std::size_t types_before = registry.types().size();
    try {
      registry.add_manifest(manifest);
      FAIL("no error for " << manifest);
    } catch (const RegistryError& e) {
      const std::string message = e.what();
      INFO(message);
      CHECK(message.find("module manifest '" + manifest.string() + "'") == 0);
      CHECK(message.find(why) != std::string::npos);
    }
    CHECK(registry.nodes().size() == before);  // nothing of it registered
    CHECK(registry.types().size() == types_before);
  };
  expect_error(write_file(dir / "truncated.json", good.substr(0, good.size() / 2)), "is not valid JSON");
  json j = json::parse(good);
  j["module"] = "missing.so";
  expect_error(write_file(dir / "missing_module.json", j.dump()), "its module 'missing.so' does not exist");
  j = json::parse(good);
  j["module"] = (kModules / "pose.so").string();
  j["node_types"][0]["params"][0].erase("type");
  expect_error(write_file(dir / "no_type.json", j.dump()),
               "node_types[0] (" + j["node_types"][0]["type"].get<std::string>() + ").params[0] has no 'type'");
  j = json::parse(good);
  j["module"] = (kModules / "pose.so").string();
  j["abi"] = 1;
  expect_error(write_file(dir / "old_abi.json", j.dump()), "built for plugin ABI 1");

  // The program: one error line naming the file, exit status 2.
  const fs::path folder = scratch("broken_folder");
  fs::copy_file(dir / "truncated.json", folder / "truncated.json");
  ::setenv("VISATEC_MODULE_PATH", folder.c_str(), 1);
  auto r = test::run_process({VISATEC_CLI, "nodes"});
  ::unsetenv("VISATEC_MODULE_PATH");
  CHECK(r.exit_code == 2);
  CHECK(r.output.rfind("visatec: error: module manifest '" + (folder / "truncated.json").string() + "': is not valid JSON", 0) == 0);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
}

TEST_CASE("a manifest older than its module is refused when the module loads") {
  const fs::path dir = scratch("stale");
  const fs::path copy = dir / "libstale_test_nodes.so";
  fs::copy_file(VISATEC_TEST_PLUGIN, copy);
  json j = json::parse(read_file(manifest_path_for(VISATEC_TEST_PLUGIN)));
  j["module"] = copy.filename().string();
  for (auto& n : j["node_types"])
    if (n["type"] == "test.Add") n["doc"] = "an older doc";
  write_file(manifest_path_for(copy), j.dump(2));
  Registry registry;
  registry.load_plugin(copy);
  CHECK(registry.plugins().empty());
  const NodeSpec* add = registry.find_node("test.Add");
  REQUIRE(add);
  CHECK_THROWS_WITH(add->make()(), Catch::Contains("node type 'test.Add' differs from its manifest") &&
                                       Catch::Contains("rebuild it"));
  CHECK(registry.plugins().empty());  // rolled back and closed
  CHECK(registry.find_node("test.Add") == add);
  CHECK_THROWS_AS(registry.find_node("test.Counter")->make()(), RegistryError);
}
