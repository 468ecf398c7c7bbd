// Node types written in Python: the contract read from a visatec.Node
// subclass, the node that runs it, and the loader of a graph's `python:` files.
//
// Every call into Python takes the interpreter's lock (the GIL) and nothing
// else, and no Python code runs while the engine waits: two Python nodes on
// two threads take turns at the lock, a serial one sees its ticks in order as
// any node does, and a concurrent one runs one tick at a time under the lock.
#include <pybind11/eval.h>
#include <pybind11/stl.h>

#include <mutex>
#include <regex>

#include "python_module.hpp"
#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::python {

namespace {

// Python's own side of the contract classes: plain attributes the C++ reader
// below looks at, so that a node class reads like a C++ node's contract.
constexpr const char* kNodeClasses = R"py(
def _format_error(kind, value, trace):
    """The traceback as Python prints it, without the import machinery's frames."""
    import traceback
    error = traceback.TracebackException(kind, value, trace)
    error.stack = traceback.StackSummary.from_list(
        [frame for frame in error.stack if not frame.filename.startswith("<frozen ")])
    return "".join(error.format()).rstrip("\n")

def _imported_module(path):
    """The module of sys.modules loaded from `path`, or None."""
    import os, sys
    for module in list(sys.modules.values()):
        file = getattr(module, "__file__", None)
        if file and os.path.realpath(file) == os.path.realpath(path):
            return module
    return None

class Input:
    """An input port: Input(name, type, doc, optional=False). `type` is a value
    type name ('image', 'float', 'pose', 'camera', ...; `visatec.nodes()` lists
    the ports' types) or 'any'."""
    def __init__(self, name, type, doc="", optional=False):
        self.name, self.type, self.doc, self.optional = name, type, doc, optional
    def __repr__(self):
        return f"visatec.Input({self.name!r}, {self.type!r})"

class Output:
    """An output port: Output(name, type, doc)."""
    def __init__(self, name, type, doc=""):
        self.name, self.type, self.doc = name, type, doc
    def __repr__(self):
        return f"visatec.Output({self.name!r}, {self.type!r})"

class Param:
    """A parameter: Param(name, default, doc, type=None, minimum=None,
    maximum=None, choices=None, length=None, path=False, existing_path=False,
    output_file=False). The type ('bool', 'int', 'float', 'string',
    'float_list') follows from the default unless given; default None with a
    type makes the parameter required."""
    def __init__(self, name, default=None, doc="", type=None, minimum=None, maximum=None, choices=None,
                 length=None, path=False, existing_path=False, output_file=False):
        self.name, self.default, self.doc, self.type = name, default, doc, type
        self.minimum, self.maximum, self.choices, self.length = minimum, maximum, choices, length
        self.path, self.existing_path, self.output_file = path or existing_path or output_file, existing_path, output_file
    def __repr__(self):
        return f"visatec.Param({self.name!r}, {self.default!r})"

class Node:
    """Base class of node types written in Python.

    class Threshold(visatec.Node):
        type = "py.Threshold"                    # area.CamelCase, as C++ node types
        doc = "Binary threshold with cv2."       # or the class's docstring
        inputs = [visatec.Input("image", "image", "an 8-bit grey image")]
        outputs = [visatec.Output("image", "image", "0 or 255")]
        params = [visatec.Param("level", 128, "the threshold", minimum=0, maximum=255)]
        concurrent = False                       # True: ticks may overlap (under the GIL)

        def open(self, context):                 # context.params, .node_id, .graph_dir
            self.level = context.params["level"]
        def process(self, context):              # context["image"], .tick, .send(), .end_of_stream()
            return cv2.threshold(context["image"], self.level, 255, cv2.THRESH_BINARY)[1]
        def close(self):
            pass

    process() sends its return value to the only output when it returns one.
    Input images are read-only NumPy arrays sharing the engine's buffer."""
    type = None
    doc = None
    inputs = ()
    outputs = ()
    params = ()
    concurrent = False
    def open(self, context):
        pass
    def process(self, context):
        raise NotImplementedError(f"{type(self).__name__}.process")
    def close(self):
        pass
)py";

// A reference to a Python object that may be dropped on any thread, also
// after the interpreter has gone (then it is left alone).
void drop(py::object& object) {
  if (!object) return;
  if (!Py_IsInitialized() || _Py_IsFinalizing()) {
    object.release();
    return;
  }
  py::gil_scoped_acquire gil;
  object = py::object();
}

// The Python traceback of the error being handled, as Python prints it.
std::string traceback_text(py::error_already_set& error) {
  try {
    return py::module_::import("visatec").attr("_format_error")(error.type(), error.value(), error.trace()).cast<std::string>();
  } catch (...) {
    return error.what();
  }
}

// Gives this thread a Python thread state it keeps, so that taking the GIL
// for a node call only takes the lock: pybind11's gil_scoped_acquire would
// otherwise make and delete a thread state on every call of an engine worker
// (several microseconds each). The engine's workers live as long as the pool.
void keep_thread_state() {
  thread_local bool kept = false;
  if (kept) return;
  PyGILState_Ensure();  // never released: the state stays with the thread
  PyEval_SaveThread();
  kept = true;
}

// What a Python node sees of a tick; valid only during its process() call.
class TickContext {
 public:
  TickContext(ProcessContext* context, const NodeSpec* spec) : context_(context), spec_(spec) {}
  ProcessContext& context() const {
    if (!context_) throw std::runtime_error("a tick's context is used after its process() returned");
    return *context_;
  }
  std::int64_t tick() const { return context().tick(); }
  py::object input(const std::string& name) const {
    const int index = spec_->input_index(std::string_view(name));
    if (index < 0) throw py::key_error("no input '" + name + "' in " + spec_->type() + "'s contract");
    return to_python(context().input_value(std::size_t(index)));
  }
  void send(const std::string& name, py::handle value) {
    const int index = spec_->output_index(std::string_view(name));
    if (index < 0) throw py::key_error("no output '" + name + "' in " + spec_->type() + "'s contract");
    const std::string& type = spec_->outputs()[std::size_t(index)].type;
    try {
      context().output_value(std::size_t(index), from_python(value, type));
    } catch (const std::invalid_argument& e) {
      throw py::type_error("output '" + name + "': " + e.what());
    }
  }
  void end_of_stream() { context().end_of_stream(); }
  void request_stop() { context().request_stop(); }
  void finish() { context_ = nullptr; }

 private:
  ProcessContext* context_;
  const NodeSpec* spec_;
};

class PythonNode final : public Node {
 public:
  explicit PythonNode(PyObject* node_class) {
    py::gil_scoped_acquire gil;
    try {
      instance_ = py::reinterpret_borrow<py::object>(node_class)();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("the Python node could not be made:\n" + traceback_text(e));
    }
  }
  ~PythonNode() override {
    drop(process_);
    drop(instance_);
  }

  void open(const OpenContext& c) override {
    spec_ = &c.spec();
    py::gil_scoped_acquire gil;
    try {
      py::dict params;
      for (const auto& [name, value] : c.params().all()) {
        const ParamSpec* p = spec_->find_param(name);
        params[py::str(name)] = p && p->path && !std::get<std::string>(value).empty()
                                    ? py::str(c.resolve_path(std::get<std::string>(value)).string())
                                    : param_to_python(value);
      }
      py::object context = py::module_::import("types").attr("SimpleNamespace")(
          py::arg("params") = params, py::arg("node_id") = c.node_id(), py::arg("graph_dir") = c.graph_dir().string());
      instance_.attr("open")(context);
      process_ = instance_.attr("process");
      single_output_ = spec_->outputs().size() == 1;
    } catch (py::error_already_set& e) {
      throw std::runtime_error("Python error in open():\n" + traceback_text(e));
    }
  }

  void process(ProcessContext& c) override {
    keep_thread_state();
    py::gil_scoped_acquire gil;
    TickContext tick(&c, spec_);
    try {
      py::object context = py::cast(&tick, py::return_value_policy::reference);
      py::object result = process_(context);
      tick.finish();
      if (!result.is_none()) {
        if (!single_output_)
          throw std::runtime_error("process() returned a value, but " + spec_->type() +
                                   " has no single output to send it to (use context.send(name, value))");
        tick = TickContext(&c, spec_);
        tick.send(spec_->outputs().front().name, result);
      }
    } catch (py::error_already_set& e) {
      tick.finish();
      throw std::runtime_error("Python error:\n" + traceback_text(e));
    }
  }

  void close() override {
    py::gil_scoped_acquire gil;
    try {
      instance_.attr("close")();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("Python error in close():\n" + traceback_text(e));
    }
  }

 private:
  py::object instance_;
  py::object process_;
  const NodeSpec* spec_ = nullptr;
  bool single_output_ = false;
};

// "FILE:LINE: class NAME" for messages about a node class.
std::string class_place(py::handle cls) {
  std::string name = py::str(cls.attr("__name__"));
  try {
    py::module_ inspect = py::module_::import("inspect");
    const std::string file = py::str(inspect.attr("getsourcefile")(cls));
    const int line = inspect.attr("getsourcelines")(cls).cast<py::tuple>()[1].cast<int>();
    return file + ":" + std::to_string(line) + ": class " + name;
  } catch (py::error_already_set&) {
    return "class " + name;
  }
}

std::optional<std::string> text_attribute(py::handle object, const char* name) {
  py::object value = object.attr(name);
  if (value.is_none()) return std::nullopt;
  if (!py::isinstance<py::str>(value)) throw std::invalid_argument(std::string(name) + " must be a string");
  return value.cast<std::string>();
}

std::optional<ParamType> param_type_named(const std::string& name) {
  for (ParamType t : {ParamType::Bool, ParamType::Int, ParamType::Float, ParamType::String, ParamType::FloatList})
    if (name == to_string(t)) return t;
  return std::nullopt;
}

ParamSpec param_from_declaration(py::handle p) {
  ParamSpec spec;
  spec.name = py::str(p.attr("name"));
  spec.doc = text_attribute(p, "doc").value_or("");
  py::object def = p.attr("default");
  if (!def.is_none()) spec.default_value = param_from_python(def);
  if (auto type = text_attribute(p, "type")) {
    auto t = param_type_named(*type);
    if (!t) throw std::invalid_argument("parameter '" + spec.name + "': type '" + *type +
                                        "' is none of bool, int, float, string, float_list");
    spec.type = *t;
    if (spec.default_value && *t == ParamType::Float && std::holds_alternative<std::int64_t>(*spec.default_value))
      spec.default_value = double(std::get<std::int64_t>(*spec.default_value));
  } else if (spec.default_value) {
    spec.type = param_type_of(*spec.default_value);
  } else {
    throw std::invalid_argument("parameter '" + spec.name + "' has neither a default nor a type");
  }
  if (!p.attr("minimum").is_none()) spec.minimum = p.attr("minimum").cast<double>();
  if (!p.attr("maximum").is_none()) spec.maximum = p.attr("maximum").cast<double>();
  if (!p.attr("length").is_none()) spec.length = p.attr("length").cast<std::size_t>();
  if (!p.attr("choices").is_none())
    for (py::handle c : p.attr("choices")) spec.choices.push_back(param_from_python(c));
  spec.path = p.attr("path").cast<bool>();
  spec.existing_path = p.attr("existing_path").cast<bool>();
  spec.output_file = p.attr("output_file").cast<bool>();
  if (spec.path && spec.type != ParamType::String)
    throw std::invalid_argument("parameter '" + spec.name + "' is a path but not a string");
  return spec;
}

}  // namespace

NodeSpec node_spec_from_class(py::handle cls, const Registry& registry) {
  py::module_ visatec = py::module_::import("visatec");
  try {
    if (!PyType_Check(cls.ptr()) || !PyObject_IsSubclass(cls.ptr(), visatec.attr("Node").ptr()))
      throw std::invalid_argument("a Python node type is a subclass of visatec.Node");
    const auto type = text_attribute(cls, "type");
    if (!type) throw std::invalid_argument("it sets no `type` (\"area.CamelCase\")");
    static const std::regex type_name(R"(^[a-z][a-z0-9_]*\.[A-Z][A-Za-z0-9]*$)");
    static const std::regex snake_case(R"(^[a-z][a-z0-9_]*$)");
    if (!std::regex_match(*type, type_name))
      throw std::invalid_argument("type '" + *type + "' is not area.CamelCase (as 'py.CannyEdges')");
    if (cls.attr("process").equal(visatec.attr("Node").attr("process")))
      throw std::invalid_argument("it defines no process(self, context)");
    auto check_name = [&](const std::string& what, const std::string& name) {
      if (!std::regex_match(name, snake_case)) throw std::invalid_argument(what + " '" + name + "' is not snake_case");
    };
    std::string doc = text_attribute(cls, "doc").value_or("");
    if (doc.empty() && !cls.attr("__doc__").is_none() && !cls.attr("__doc__").equal(visatec.attr("Node").attr("__doc__")))
      doc = py::str(py::module_::import("inspect").attr("cleandoc")(cls.attr("__doc__")));
    NodeSpec spec(*type, doc);
    auto port_type = [&](py::handle port, const std::string& what) {
      const std::string name = py::str(port.attr("name"));
      check_name(what, name);
      const std::string t = py::str(port.attr("type"));
      if (t != kAnyType && !registry.find_type(t)) {
        std::vector<std::string> names;
        for (const TypeInfo* info : registry.types()) names.push_back(info->name);
        const std::string near = nearest_name(t, names);
        throw std::invalid_argument(what + " '" + name + "': unknown value type '" + t + "'" +
                                    (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      return std::pair{name, t};
    };
    for (py::handle port : cls.attr("inputs")) {
      if (!py::isinstance(port, visatec.attr("Input"))) throw std::invalid_argument("`inputs` holds visatec.Input ports");
      auto [name, t] = port_type(port, "input");
      spec.add_input(name, t, text_attribute(port, "doc").value_or(""), port.attr("optional").cast<bool>());
    }
    for (py::handle port : cls.attr("outputs")) {
      if (!py::isinstance(port, visatec.attr("Output"))) throw std::invalid_argument("`outputs` holds visatec.Output ports");
      auto [name, t] = port_type(port, "output");
      spec.add_output(name, t, text_attribute(port, "doc").value_or(""));
    }
    for (py::handle p : cls.attr("params")) {
      if (!py::isinstance(p, visatec.attr("Param"))) throw std::invalid_argument("`params` holds visatec.Param parameters");
      ParamSpec param = param_from_declaration(p);
      check_name("parameter", param.name);
      spec.param_spec(std::move(param));
    }
    spec.concurrent(cls.attr("concurrent").cast<bool>());
    PyObject* borrowed = cls.ptr();
    spec.factory([borrowed] { return std::make_unique<PythonNode>(borrowed); });
    if (std::string why = contract_problem(spec); !why.empty()) throw std::invalid_argument(why);
    return spec;
  } catch (py::error_already_set& e) {
    throw RegistryError(class_place(cls) + ": " + traceback_text(e));
  } catch (const std::exception& e) {
    throw RegistryError(class_place(cls) + ": " + e.what());
  }
}

void load_python_file(Registry& registry, const std::filesystem::path& file) {
  py::gil_scoped_acquire gil;
  const std::string path = std::filesystem::absolute(file).lexically_normal().string();
  // One module per file and process, kept in visatec._node_files (it holds
  // the classes the registries' contracts borrow).
  py::module_ visatec = py::module_::import("visatec");
  py::dict files = visatec.attr("_node_files");
  py::object module;
  if (files.contains(path)) {
    module = files[py::str(path)];
  } else if (py::object imported = visatec.attr("_imported_module")(path); !imported.is_none()) {
    module = imported;  // imported by Python already: the same classes, the same module state
    files[py::str(path)] = module;
  } else {
    try {
      py::module_ sys = py::module_::import("sys");
      const std::string folder = std::filesystem::path(path).parent_path().string();
      if (!sys.attr("path").contains(folder)) sys.attr("path").attr("append")(folder);
      py::module_ util = py::module_::import("importlib.util");
      const std::string name = "visatec_nodes_" + std::to_string(std::hash<std::string>{}(path));
      py::object spec = util.attr("spec_from_file_location")(name, path);
      module = util.attr("module_from_spec")(spec);
      sys.attr("modules")[py::str(name)] = module;
      try {
        spec.attr("loader").attr("exec_module")(module);
      } catch (py::error_already_set&) {
        sys.attr("modules").attr("pop")(name, py::none());  // the next load reports it again
        throw;
      }
    } catch (py::error_already_set& e) {
      throw RegistryError("Python file '" + file.string() + "' failed to load:\n" + traceback_text(e));
    }
    files[py::str(path)] = module;
  }
  py::object node_base = visatec.attr("Node");
  const std::string module_name = py::str(module.attr("__name__"));
  for (auto item : module.attr("__dict__").cast<py::dict>()) {
    py::handle value = item.second;
    if (!PyType_Check(value.ptr()) || value.ptr() == node_base.ptr() ||
        !PyObject_IsSubclass(value.ptr(), node_base.ptr()))
      continue;
    if (py::str(value.attr("__module__")).cast<std::string>() != module_name) continue;  // imported, not defined here
    NodeSpec spec = node_spec_from_class(value, registry);
    if (const NodeSpec* known = registry.find_node(spec.type())) {
      if (node_contract_json(*known) == node_contract_json(spec)) continue;  // this file, read before
    }
    try {
      registry.add_spec(std::move(spec));
    } catch (const RegistryError& e) {
      throw RegistryError(class_place(value) + ": " + e.what());
    }
  }
}

void define_node_support(py::module_& m) {
  py::exec(kNodeClasses, m.attr("__dict__"));
  m.attr("_node_files") = py::dict();
  py::class_<TickContext>(m, "TickContext", "What process() sees of one tick (valid during the call only).")
      .def_property_readonly("tick", &TickContext::tick, "the tick number, 0, 1, 2, ...")
      .def("__getitem__", &TickContext::input, py::arg("name"),
           "the value on input `name`, None when it is empty (an optional input)")
      .def("input", &TickContext::input, py::arg("name"), "the same as context[name]")
      .def("send", &TickContext::send, py::arg("name"), py::arg("value"), "sends `value` on output `name`")
      .def("end_of_stream", &TickContext::end_of_stream, "a source has nothing more: the run ends after this tick")
      .def("request_stop", &TickContext::request_stop, "ends the run (a loop that converged)");
}

}  // namespace visatec::python
