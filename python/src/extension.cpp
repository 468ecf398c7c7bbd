// The `visatec` extension module, imported from Python: the interpreter that
// imports it runs the graphs' Python nodes (python_nodes.hpp).
#include "python_module.hpp"
#include "visatec/engine/python_nodes.hpp"

PYBIND11_MODULE(visatec, m) {
  visatec::python::define_module(m);
  visatec::set_python_node_loader(&visatec::python::load_python_file);
}
