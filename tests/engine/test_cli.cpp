// The `visatec` program end to end: exit codes, outputs, threads, signals,
// traces and the HTML viewer in a real browser.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "support/process_helpers.hpp"

namespace fs = std::filesystem;
using visatec::test::run_process;

namespace {

fs::path scratch(const std::string& name) { return visatec::test::scratch_folder(name); }

using visatec::test::write_file;

}  // namespace

TEST_CASE("visatec --version and --help answer and exit 0") {
  auto v = run_process({VISATEC_CLI, "--version"});
  CHECK(v.exit_code == 0);
  CHECK(v.output.find("visatec 0.") != std::string::npos);
  for (const char* command : {"run", "validate", "nodes", "graph", "trace"}) {
    auto h = run_process({VISATEC_CLI, command, "--help"});
    INFO(command);
    CHECK(h.exit_code == 0);
    CHECK(h.output.find("Usage") != std::string::npos);
  }
  auto bad = run_process({VISATEC_CLI, "run"});
  CHECK(bad.exit_code == 2);
}

TEST_CASE("example_edges writes one masked edge image per input image") {
  const fs::path out = scratch("edges");
  auto r = run_process({VISATEC_CLI, "run", std::string(VISATEC_SOURCE_DIR) + "/pipelines/example_edges.yaml", "--set",
                        "output=" + out.string()});
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  int images = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    cv::Mat m = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
    CHECK(m.type() == CV_8UC1);
    CHECK(cv::countNonZero(m) > 0);
    ++images;
  }
  CHECK(images == 3);
}

TEST_CASE("visatec nodes --json lists every type with ports and params") {
  auto r = run_process({VISATEC_CLI, "nodes", "--json"});
  REQUIRE(r.exit_code == 0);
  auto doc = nlohmann::json::parse(r.output);
  REQUIRE(doc.is_array());
  bool found = false;
  for (const auto& n : doc) {
    CHECK(n.contains("type"));
    CHECK(n.contains("doc"));
    CHECK(n["inputs"].is_array());
    CHECK(n["outputs"].is_array());
    CHECK(n["params"].is_array());
    if (n["type"] == "image.GaussianBlur") {
      found = true;
      CHECK(n["params"][0]["name"] == "sigma");
      CHECK(n["params"][0]["type"] == "float");
      CHECK(n["params"][0]["default"] == 1.0);
      CHECK(n["inputs"][0]["type"] == "image");
    }
  }
  CHECK(found);
  auto plugin = run_process({VISATEC_CLI, "nodes", "test.Spin", "--plugin", VISATEC_TEST_PLUGIN});
  CHECK(plugin.exit_code == 0);
  CHECK(plugin.output.find("milliseconds") != std::string::npos);
  auto unknown = run_process({VISATEC_CLI, "nodes", "image.Sobl"});
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.output.find("did you mean 'image.Sobel'?") != std::string::npos);
}

TEST_CASE("a failing node exits 1 naming node, type and tick, outputs already written stay") {
  const fs::path dir = scratch("failure");
  const fs::path graph = write_file(dir / "fail.yaml", R"(
plugins: [")" + std::string(VISATEC_TEST_PLUGIN) + R"("]
nodes:
  count: {type: test.Counter, params: {count: 100}}
  fail: {type: test.Fail, params: {at: 4}, inputs: {value: count.value}}
  add: {type: test.Add, inputs: {value: fail.value}}
)");
  auto r = run_process({VISATEC_CLI, "run", graph.string(), "--trace", (dir / "trace.json").string()});
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("node 'fail' (test.Fail) failed at tick 4: injected failure") != std::string::npos);
  CHECK(fs::exists(dir / "trace.json"));
}

TEST_CASE("visatec run --threads 1 uses one core: CPU time / wall time <= 1.1") {
  const fs::path dir = scratch("one_core");
  // Two independent CPU-bound branches: with more threads they would overlap.
  const fs::path graph = write_file(dir / "spin.yaml", R"(
plugins: [")" + std::string(VISATEC_TEST_PLUGIN) + R"("]
nodes:
  count: {type: test.Counter, params: {count: 40}}
  left: {type: test.Spin, params: {milliseconds: 10}, inputs: {value: count.value}}
  right: {type: test.Spin, params: {milliseconds: 10}, inputs: {value: count.value}}
)");
  auto r = run_process({VISATEC_CLI, "run", graph.string(), "--threads", "1"});
  REQUIRE(r.exit_code == 0);
  INFO("cpu " << r.cpu_seconds << " s, wall " << r.wall_seconds << " s");
  CHECK(r.wall_seconds > 0.7);
  CHECK(r.cpu_seconds / r.wall_seconds <= 1.1);
}

TEST_CASE("SIGINT stops a run cleanly and still writes the trace") {
  const fs::path dir = scratch("sigint");
  const fs::path graph = write_file(dir / "endless.yaml", R"(
plugins: [")" + std::string(VISATEC_TEST_PLUGIN) + R"("]
nodes:
  count: {type: test.Counter, params: {count: 0}}
  work: {type: test.Spin, params: {milliseconds: 2, sleep: true}, inputs: {value: count.value}}
)");
  const fs::path trace = dir / "trace.json";
  pid_t pid = fork();
  if (pid == 0) {
    int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(VISATEC_CLI, VISATEC_CLI, "run", graph.c_str(), "--trace", trace.c_str(), nullptr);
    ::_exit(127);
  }
  // Once its handler is in place (the graph is loaded, the run starts), and then a
  // few ticks: the run is endless, so waiting longer only adds trace events.
  const bool handler_installed = visatec::test::wait_for_signal_handler(pid, VISATEC_CLI, SIGINT);
  if (!handler_installed) ::kill(pid, SIGKILL), ::waitpid(pid, nullptr, 0);
  REQUIRE(handler_installed);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  ::waitpid(pid, &status, 0);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  REQUIRE(fs::exists(trace));
  std::ifstream in(trace);
  auto doc = nlohmann::json::parse(in);
  CHECK(doc["traceEvents"].size() > 10);
}

TEST_CASE("trace summary and trace html work on a real trace, the page renders in headless Chromium") {
  const fs::path dir = scratch("html");
  const fs::path trace = dir / "edges.json";
  auto run = run_process({VISATEC_CLI, "run", std::string(VISATEC_SOURCE_DIR) + "/pipelines/example_edges.yaml",
                          "--set", "output=" + (dir / "out").string(), "--trace", trace.string()});
  REQUIRE(run.exit_code == 0);
  auto summary = run_process({VISATEC_CLI, "trace", "summary", trace.string()});
  REQUIRE(summary.exit_code == 0);
  CHECK(summary.output.find("critical path") != std::string::npos);
  CHECK(summary.output.find("image.GaussianBlur") != std::string::npos);
  const fs::path html = dir / "edges.html";
  auto page = run_process({VISATEC_CLI, "trace", "html", trace.string(), "-o", html.string()});
  REQUIRE(page.exit_code == 0);
  std::ifstream in(html);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("http") == std::string::npos);  // self-contained: nothing to fetch

  const char* chromium = "/usr/bin/chromium";
  REQUIRE(fs::exists(chromium));  // tools/install-deps.sh installs it
  auto dom = run_process({chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                          "--disable-background-networking", "--disable-component-update", "--disable-sync",
                          "--user-data-dir=" + (dir / "profile").string(), "--dump-dom", "file://" + html.string()});
  INFO(dom.output.substr(0, 2000));
  REQUIRE(dom.exit_code == 0);
  // The script ran: it marks the body, fills the table and the status line.
  CHECK(dom.output.find("data-rendered=\"21\"") != std::string::npos);
  CHECK(dom.output.find("class=\"node-row\"") != std::string::npos);
  CHECK(dom.output.find("21 events on") != std::string::npos);
  CHECK(dom.output.find("Critical path") != std::string::npos);
}

TEST_CASE("visatec graph prints dot and mermaid") {
  auto dot = run_process({VISATEC_CLI, "graph", std::string(VISATEC_SOURCE_DIR) + "/pipelines/example_edges.yaml"});
  REQUIRE(dot.exit_code == 0);
  CHECK(dot.output.find("digraph \"edges\"") != std::string::npos);
  CHECK(dot.output.find("\"read\" -> \"blur\"") != std::string::npos);
  auto mermaid = run_process(
      {VISATEC_CLI, "graph", std::string(VISATEC_SOURCE_DIR) + "/pipelines/example_edges.yaml", "--format", "mermaid"});
  CHECK(mermaid.output.find("flowchart LR") != std::string::npos);
}

TEST_CASE("prepare: a graph runs its prepare step first when the step's file is missing, then reuses it") {
  const fs::path dir = scratch("prepare");
  const fs::path out = dir / "edges";
  const std::string source = VISATEC_SOURCE_DIR;
  // The main graph reads what the prepare step writes: before the step has run
  // its image.Read has nothing to read, so validate checks its structure only.
  write_file(dir / "main.yaml",
             "graph: uses_edges\n"
             "params: {out: " + out.string() + "}\n"
             "prepare:\n"
             "  - graph: " + source + "/pipelines/example_edges.yaml\n"
             "    unless_exists: \"${out}/edges_000.png\"\n"
             "    set: {output: \"${out}\"}\n"
             "nodes:\n"
             "  read: {type: image.Read, params: {path: \"${out}/edges_*.png\"}}\n");
  auto validate = run_process({VISATEC_CLI, "validate", (dir / "main.yaml").string()});
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
  CHECK(validate.output.find("structure only") != std::string::npos);
  CHECK_FALSE(fs::exists(out));  // validate runs nothing

  auto first = run_process({VISATEC_CLI, "run", (dir / "main.yaml").string()});
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK(first.output.find("preparing with") != std::string::npos);
  CHECK(fs::exists(out / "edges_002.png"));
  CHECK(first.output.find("uses_edges: 3 ticks") != std::string::npos);

  auto second = run_process({VISATEC_CLI, "run", (dir / "main.yaml").string()});
  INFO(second.output);
  REQUIRE(second.exit_code == 0);
  CHECK(second.output.find("preparing with") == std::string::npos);
  auto again = run_process({VISATEC_CLI, "validate", (dir / "main.yaml").string()});
  CHECK(again.exit_code == 0);
  CHECK(again.output.find("structure only") == std::string::npos);

  // A failing prepare step stops the run before the graph starts, naming it.
  write_file(dir / "failing.yaml",
             "graph: failing\n"
             "prepare:\n"
             "  - graph: " + source + "/pipelines/example_edges.yaml\n"
             "    set: {input: " + (dir / "no_such_images").string() + "/*.png}\n"
             "nodes:\n"
             "  read: {type: image.Read, params: {path: " + source + "/pipelines/images/*.*}}\n");
  auto failing = run_process({VISATEC_CLI, "run", (dir / "failing.yaml").string()});
  INFO(failing.output);
  CHECK(failing.exit_code == 2);
  CHECK(failing.output.find("the prepare step") != std::string::npos);
}
