// lib/visatec/visatec_python.so: the interpreter inside a visatec program,
// loaded by the engine for the first `python:` file of a graph. `import
// visatec` in the node files finds the module built in here.
#include <pybind11/embed.h>

#include <cstdlib>

#include "python_module.hpp"
#include "visatec/engine/plugin.hpp"
#include "visatec/engine/python_nodes.hpp"

PYBIND11_EMBEDDED_MODULE(visatec, m) { visatec::python::define_module(m); }

namespace {

// The interpreter is never finalised (nodes may hold Python objects until the
// program ends); what Python printed is flushed at exit.
void flush_python_output() {
  if (!Py_IsInitialized()) return;
  PyGILState_STATE state = PyGILState_Ensure();
  PyRun_SimpleString("import sys\nsys.stdout.flush()\nsys.stderr.flush()\n");
  PyGILState_Release(state);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int visatec_python_entry(int abi_version) {
  if (abi_version != VISATEC_PLUGIN_ABI_VERSION) return VISATEC_PLUGIN_ABI_VERSION;
  if (!Py_IsInitialized()) {
    Py_InitializeEx(0);  // no signal handlers: Ctrl-C stays the program's
    PyRun_SimpleString("import sys\nsys.argv = ['visatec']\n");  // libraries that read it expect one
    PyEval_SaveThread();  // the engine's threads take the lock when they call Python
    std::atexit(flush_python_output);
  }
  visatec::set_python_node_loader(&visatec::python::load_python_file);
  return 0;
}
