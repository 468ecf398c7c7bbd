// The `visatec` module: registries, graphs loaded from YAML or built in code,
// runs, node contracts and traces.
//
// Python node classes in a graph are borrowed by its contracts and owned by
// the Python objects (Registry, GraphBuilder, Graph) that hold the graph,
// which show them to Python's garbage collector: a cycle through a node
// class and the graph holding it is freed like any Python cycle.
#include <dlfcn.h>
#include <pybind11/eval.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "python_module.hpp"
#include "visatec/engine/executor.hpp"
#include "visatec/engine/graph_loader.hpp"
#include "visatec/engine/module_directories.hpp"
#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/python_nodes.hpp"
#include "visatec/engine/trace.hpp"

namespace visatec::python {

namespace {

constexpr const char* kErrorClasses = R"py(
class GraphError(Exception):
    """A graph that does not check: `diagnostics` lists every problem
    (visatec.Diagnostic: file, line, column, message, notes), str() prints
    them as `visatec validate` does (FILE:LINE:COL: error: MESSAGE)."""
    def __init__(self, text, diagnostics):
        super().__init__(text)
        self.diagnostics = diagnostics

class RunError(Exception):
    """A run that failed: `report` is the visatec.RunReport (error, error_node,
    error_tick); the message names the node id, type and tick and keeps a
    Python node's traceback."""
    def __init__(self, text, report):
        super().__init__(text)
        self.report = report
)py";

// The folders of the node modules' manifests: $VISATEC_MODULE_PATH, else
// lib/visatec/modules beside the engine's library (build tree and install).
std::vector<std::filesystem::path> installed_module_directories() {
  std::vector<std::filesystem::path> installed;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&load_graph_file), &info) != 0 && info.dli_fname)
    installed.push_back(std::filesystem::path(info.dli_fname).parent_path() / "visatec" / "modules");
  return module_directories(installed);
}

// What keeps Python node classes alive for a C++ object, seen by the GC.
struct PythonReferences {
  std::vector<py::object> classes;
  int traverse(visitproc visit, void* arg) const {
    for (const auto& c : classes) Py_VISIT(c.ptr());
    return 0;
  }
};

struct PyRegistry {
  std::shared_ptr<Registry> registry = std::make_shared<Registry>();
  PythonReferences references;
  PyRegistry() {
    for (const auto& folder : installed_module_directories()) registry->add_module_directory(folder);
  }
};

struct PyGraph {
  std::shared_ptr<Registry> registry;  // its contracts live there: it outlives the graph
  std::optional<GraphDefinition> definition;
  PythonReferences references;
  const GraphDefinition& graph() const {
    if (!definition) throw std::runtime_error("the graph was cleared (collected as part of a reference cycle)");
    return *definition;
  }
};

struct PyBuilder {
  std::shared_ptr<Registry> registry;
  PythonReferences references;
  GraphBuilder builder;
  explicit PyBuilder(const PyRegistry& r) : registry(r.registry), references(r.references), builder(*registry) {}
};

// tp_traverse / tp_clear for a bound type T with `references` (and what tp_clear drops).
template <class T>
py::custom_type_setup gc_support(void (*clear)(T&)) {
  static void (*clear_function)(T&) = clear;
  return py::custom_type_setup([](PyHeapTypeObject* heap_type) {
    auto* type = &heap_type->ht_type;
    type->tp_flags |= Py_TPFLAGS_HAVE_GC;
    type->tp_traverse = [](PyObject* self, visitproc visit, void* arg) {
      Py_VISIT(Py_TYPE(self));
      try {
        return py::cast<T&>(py::handle(self)).references.traverse(visit, arg);
      } catch (const py::cast_error&) {
        return 0;  // not constructed (yet)
      }
    };
    type->tp_clear = [](PyObject* self) {
      try {
        T& object = py::cast<T&>(py::handle(self));
        clear_function(object);
        object.references.classes.clear();
      } catch (const py::cast_error&) {
      }
      return 0;
    };
  });
}

py::object error_class(const char* name) { return py::module_::import("visatec").attr(name); }

[[noreturn]] void throw_graph_error(const std::vector<Diagnostic>& diagnostics) {
  py::object error = error_class("GraphError")(format_diagnostics(diagnostics), py::cast(diagnostics));
  PyErr_SetObject(error.get_type().ptr(), error.ptr());
  throw py::error_already_set();
}

PyGraph graph_from(BuildResult result, std::shared_ptr<Registry> registry, PythonReferences references) {
  if (!result.ok()) throw_graph_error(result.diagnostics);
  return PyGraph{std::move(registry), std::move(*result.graph), std::move(references)};
}

PyRegistry& registry_or_default(std::optional<PyRegistry*> given, std::optional<PyRegistry>& made) {
  if (given && *given) return **given;
  made.emplace();
  return *made;
}

py::object node_types(const Registry& registry, std::vector<const NodeSpec*> specs) {
  return py::module_::import("json").attr("loads")(node_types_json(registry, specs));
}

RunReport run(const PyGraph& graph, int threads, int max_in_flight, std::int64_t max_ticks,
              std::optional<std::filesystem::path> trace, bool check) {
  RunOptions options;
  options.threads = threads;
  options.max_in_flight = max_in_flight;
  options.max_ticks = max_ticks;
  options = merge_run_settings(graph.graph(), options);
  if (trace) options.trace_file = *trace;
  // The run goes on a thread of its own while this one, the GIL released for
  // the Python nodes on the engine's threads, looks for Ctrl-C every 50 ms:
  // a KeyboardInterrupt stops the ticks as `visatec run` does on SIGINT and
  // is raised once the run has ended (its trace written).
  std::atomic<bool> interrupt{false};
  options.interrupt = &interrupt;
  RunReport report;
  std::exception_ptr failure;
  bool keyboard_interrupt = false;
  {
    py::gil_scoped_release unlocked;
    std::mutex mutex;
    std::condition_variable ended;
    bool done = false;
    std::thread runner([&] {
      try {
        report = run_graph(graph.graph(), options);
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      ended.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!ended.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (keyboard_interrupt) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) keyboard_interrupt = true;  // the error stays set until raised below
      }
      if (keyboard_interrupt) interrupt.store(true);
      lock.lock();
    }
    lock.unlock();
    runner.join();
  }
  if (keyboard_interrupt) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
  if (check && !report.ok) {
    py::object error = error_class("RunError")(report.error, py::cast(report));
    PyErr_SetObject(error.get_type().ptr(), error.ptr());
    throw py::error_already_set();
  }
  return report;
}

py::dict node_dict(const NodeDefinition& n) {
  py::dict params;
  for (const auto& [name, value] : n.params.all()) params[py::str(name)] = param_to_python(value);
  py::dict d;
  d["id"] = n.id;
  d["type"] = n.type();
  d["params"] = params;
  return d;
}

// "node.port" into its two names.
std::pair<std::string, std::string> port_path(const std::string& text) {
  const auto dot = text.find('.');
  if (dot == std::string::npos) throw std::invalid_argument("'" + text + "' is no NODE.PORT");
  return {text.substr(0, dot), text.substr(dot + 1)};
}

}  // namespace

void define_module(py::module_& m) {
  m.doc() = "visatec: typed dataflow graphs for robot vision (load, build, run and inspect graphs; Python nodes)";
  py::exec(kErrorClasses, m.attr("__dict__"));
  py::register_exception<RegistryError>(m, "RegistryError", PyExc_RuntimeError);
  define_values(m);
  define_node_support(m);

  py::class_<Diagnostic>(m, "Diagnostic", "One problem of a graph, where it was written.")
      .def_property_readonly("file", [](const Diagnostic& d) { return d.where.file; })
      .def_property_readonly("line", [](const Diagnostic& d) { return d.where.line; }, "1-based; 0: no file position")
      .def_property_readonly("column", [](const Diagnostic& d) { return d.where.column; })
      .def_readonly("message", &Diagnostic::message)
      .def_readonly("notes", &Diagnostic::notes)
      .def("__str__", [](const Diagnostic& d) { return format_diagnostic(d); })
      .def("__repr__", [](const Diagnostic& d) { return "<visatec.Diagnostic " + format_diagnostic(d) + ">"; });

  py::class_<RunReport>(m, "RunReport", "How a run ended.")
      .def_readonly("ok", &RunReport::ok)
      .def_readonly("interrupted", &RunReport::interrupted)
      .def_readonly("ticks", &RunReport::ticks, "ticks issued")
      .def_readonly("wall_seconds", &RunReport::wall_seconds)
      .def_readonly("error", &RunReport::error, "\"node 'x' (type) failed at tick N: ...\" when not ok")
      .def_readonly("error_node", &RunReport::error_node)
      .def_readonly("error_tick", &RunReport::error_tick)
      .def("__repr__", [](const RunReport& r) {
        return "<visatec.RunReport " + std::string(r.ok ? "ok" : "failed") + ", " + std::to_string(r.ticks) + " ticks>";
      });

  py::class_<PyRegistry>(m, "Registry", gc_support<PyRegistry>([](PyRegistry&) {}),
                         "Node types and value types: the node modules' manifests, plugins and Python node classes.")
      .def(py::init<>())
      .def("load_plugin", [](PyRegistry& r, const std::filesystem::path& p) { r.registry->load_plugin(p); },
           py::arg("library"), "a plugin library (its manifest is read when it has one)")
      .def("load_python", [](PyRegistry& r, const std::filesystem::path& p) { load_python_nodes(*r.registry, p); },
           py::arg("file"), "the node classes of a Python file, as a graph's `python:` list loads them")
      .def(
          "add",
          [](PyRegistry& r, py::object cls) {
            r.registry->add_spec(node_spec_from_class(cls, *r.registry));
            r.references.classes.push_back(cls);
          },
          py::arg("node_class"), "registers a visatec.Node subclass as a node type")
      .def_property_readonly("node_types", [](const PyRegistry& r) { return r.registry->node_type_names(); })
      .def_property_readonly("value_types", [](const PyRegistry& r) {
        std::vector<std::string> names;
        for (const TypeInfo* t : r.registry->types()) names.push_back(t->name);
        return names;
      });

  py::class_<PyGraph>(m, "Graph", gc_support<PyGraph>([](PyGraph& g) {
                        g.definition.reset();
                        g.registry.reset();
                      }),
                      "A checked graph (visatec.load or GraphBuilder.build); immutable.")
      .def_property_readonly("name", [](const PyGraph& g) { return g.graph().name(); })
      .def_property_readonly("description", [](const PyGraph& g) { return g.graph().description(); })
      .def_property_readonly("file", [](const PyGraph& g) { return g.graph().file(); })
      .def_property_readonly("params", [](const PyGraph& g) {
        py::dict d;
        for (const auto& [name, value] : g.graph().params()) d[py::str(name)] = param_to_python(value);
        return d;
      }, "the graph parameters after the overrides")
      .def_property_readonly("nodes", [](const PyGraph& g) {
        py::list out;
        for (const auto& n : g.graph().nodes()) out.append(node_dict(n));
        return out;
      }, "[{id, type, params}] in the order they were added")
      .def_property_readonly("edges", [](const PyGraph& g) {
        py::list out;
        for (const auto& e : g.graph().edges()) {
          py::dict d;
          d["from"] = g.graph().output_name(e.from);
          d["to"] = g.graph().input_name(e.to);
          d["feedback"] = e.feedback;
          out.append(d);
        }
        return out;
      }, "[{from: 'node.port', to: 'node.port', feedback}]")
      .def_property_readonly("prepare", [](const PyGraph& g) {
        py::list out;
        for (const auto& s : g.graph().prepare()) {
          py::dict d;
          d["graph"] = s.graph;
          d["unless_exists"] = s.unless_exists;
          d["pending"] = s.pending();
          d["set"] = s.overrides;
          out.append(d);
        }
        return out;
      }, "the prepare steps [{graph, unless_exists, pending, set}] (visatec run runs the pending ones first; Graph.run() does not: pipelines/plot_demonstrator.py shows how)")
      .def("node_types", [](const PyGraph& g) {
        std::vector<const NodeSpec*> specs;
        for (const auto& n : g.graph().nodes())
          if (std::find(specs.begin(), specs.end(), n.spec) == specs.end()) specs.push_back(n.spec);
        return node_types(*g.registry, specs);
      }, "the contracts of the graph's node types, as visatec.nodes()")
      .def("run", &run, py::arg("threads") = 0, py::arg("max_in_flight") = 0, py::arg("max_ticks") = -1,
           py::arg("trace") = py::none(), py::arg("check") = true,
           "runs the graph to its end (the graph's `run:` settings under these); raises RunError on a node failure "
           "unless check=False; trace: a Chrome trace-event file to write. Ctrl-C stops the ticks, lets those in "
           "flight finish and raises KeyboardInterrupt")
      .def("__repr__", [](const PyGraph& g) {
        return "<visatec.Graph '" + g.graph().name() + "', " + std::to_string(g.graph().nodes().size()) + " nodes>";
      });

  m.def(
      "load",
      [](const std::filesystem::path& file, std::vector<std::string> set, std::vector<std::filesystem::path> plugins,
         bool structure_only, std::optional<PyRegistry*> registry) {
        std::optional<PyRegistry> made;
        PyRegistry& r = registry_or_default(registry, made);
        LoadOptions options;
        options.overrides = std::move(set);
        options.plugins = std::move(plugins);
        options.structure_only = structure_only;
        return graph_from(load_graph_file(file, *r.registry, options), r.registry, r.references);
      },
      py::arg("file"), py::arg("set") = std::vector<std::string>{}, py::arg("plugins") = std::vector<std::filesystem::path>{},
      py::arg("structure_only") = false, py::arg("registry") = py::none(),
      "loads and checks a graph file (set: ['NAME=VALUE', 'NODE.PARAM=VALUE']); raises GraphError with every "
      "diagnostic, as `visatec validate` prints them");
  m.def(
      "validate",
      [](const std::filesystem::path& file, std::vector<std::string> set, std::vector<std::filesystem::path> plugins) {
        PyRegistry r;
        LoadOptions options;
        options.overrides = std::move(set);
        options.plugins = std::move(plugins);
        return load_graph_file(file, *r.registry, options).diagnostics;
      },
      py::arg("file"), py::arg("set") = std::vector<std::string>{}, py::arg("plugins") = std::vector<std::filesystem::path>{},
      "every diagnostic of a graph file (empty: it checks)");
  m.def(
      "nodes",
      [](std::optional<std::string> type, std::optional<PyRegistry*> registry) {
        std::optional<PyRegistry> made;
        PyRegistry& r = registry_or_default(registry, made);
        std::vector<const NodeSpec*> specs;
        if (type) {
          const NodeSpec* spec = r.registry->find_node(*type);
          if (!spec) {
            const std::string near = nearest_name(*type, r.registry->node_type_names());
            throw py::key_error("unknown node type '" + *type + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
          }
          specs.push_back(spec);
        } else {
          specs = r.registry->nodes();
        }
        return node_types(*r.registry, specs);
      },
      py::arg("type") = py::none(), py::arg("registry") = py::none(),
      "the node types' contracts as `visatec nodes --json` prints them: [{type, doc, kind, concurrent, inputs, "
      "outputs, params, module}]");

  py::class_<PyBuilder>(m, "GraphBuilder", gc_support<PyBuilder>([](PyBuilder& b) { b.builder = GraphBuilder(*b.registry); }),
                        "A graph assembled in code, checked by build() as a graph file is.")
      .def(py::init([](std::optional<PyRegistry*> registry) {
             std::optional<PyRegistry> made;
             return std::make_unique<PyBuilder>(registry_or_default(registry, made));
           }),
           py::arg("registry") = py::none())
      .def(
          "add_node",
          [](PyBuilder& b, std::string id, py::object type, py::kwargs params) -> PyBuilder& {
            auto node = [&] {
              if (py::isinstance<py::str>(type)) return b.builder.add_node(std::move(id), type.cast<std::string>());
              b.references.classes.push_back(type);
              return b.builder.add_node(std::move(id), node_spec_from_class(type, *b.registry));
            }();
            for (auto [name, value] : params) node.param(name.cast<std::string>(), param_from_python(value));
            return b;
          },
          py::arg("id"), py::arg("type"), "a node of a registered type name or of a visatec.Node subclass; keyword "
          "arguments are its parameters", py::return_value_policy::reference_internal)
      .def(
          "connect",
          [](PyBuilder& b, const std::string& from, const std::string& to) -> PyBuilder& {
            auto [from_node, from_port] = port_path(from);
            auto [to_node, to_port] = port_path(to);
            b.builder.connect(from_node, from_port, to_node, to_port);
            return b;
          },
          py::arg("source"), py::arg("target"), "an edge 'node.output' -> 'node.input'",
          py::return_value_policy::reference_internal)
      .def(
          "connect_feedback",
          [](PyBuilder& b, const std::string& from, const std::string& to, py::object seed) -> PyBuilder& {
            auto [from_node, from_port] = port_path(from);
            auto [to_node, to_port] = port_path(to);
            b.builder.connect_feedback(from_node, from_port, to_node, to_port, from_python(seed, kAnyType));
            return b;
          },
          py::arg("source"), py::arg("target"), py::arg("seed"),
          "a feedback edge: the value of tick t arrives at tick t + 1, `seed` at tick 0",
          py::return_value_policy::reference_internal)
      .def(
          "build", [](const PyBuilder& b) { return graph_from(b.builder.build(), b.registry, b.references); },
          "checks the graph: a Graph, or GraphError with every problem");

  py::class_<TraceEvent>(m, "TraceEvent", "One node call of a trace.")
      .def_readonly("name", &TraceEvent::name, "node id")
      .def_readonly("category", &TraceEvent::category, "node type")
      .def_readonly("tick", &TraceEvent::tick)
      .def_readonly("thread", &TraceEvent::thread)
      .def_readonly("start_us", &TraceEvent::start_us)
      .def_readonly("duration_us", &TraceEvent::duration_us);
  py::class_<NodeTiming>(m, "NodeTiming", "Per node of a trace summary.")
      .def_readonly("node", &NodeTiming::node)
      .def_readonly("type", &NodeTiming::type)
      .def_readonly("calls", &NodeTiming::calls)
      .def_readonly("total_ms", &NodeTiming::total_ms)
      .def_readonly("mean_ms", &NodeTiming::mean_ms)
      .def_readonly("p50_ms", &NodeTiming::p50_ms)
      .def_readonly("p95_ms", &NodeTiming::p95_ms)
      .def_readonly("max_ms", &NodeTiming::max_ms)
      .def_readonly("share", &NodeTiming::share, "total / wall time");
  py::class_<TraceSummary>(m, "TraceSummary", "What `visatec trace summary` prints; str() prints it.")
      .def_readonly("nodes", &TraceSummary::nodes, "by total time, largest first")
      .def_readonly("wall_ms", &TraceSummary::wall_ms)
      .def_readonly("ticks", &TraceSummary::ticks)
      .def_readonly("critical_path", &TraceSummary::critical_path)
      .def_readonly("critical_path_ms", &TraceSummary::critical_path_ms)
      .def("__str__", &format_summary);
  py::class_<Trace>(m, "Trace", "A trace written by a run with a trace file.")
      .def_readonly("events", &Trace::events)
      .def_readonly("nodes", &Trace::nodes, "node ids in graph order")
      .def_readonly("graph_name", &Trace::graph_name)
      .def_readonly("wall_us", &Trace::wall_us)
      .def("summary", &summarize_trace, "per node calls and times, and the critical path");
  m.def("read_trace", &read_trace, py::arg("file"), "reads a trace file (raises RuntimeError for a malformed one)");
}

}  // namespace visatec::python
