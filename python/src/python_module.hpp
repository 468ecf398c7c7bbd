#pragma once
// The `visatec` Python module's parts, shared by the extension module
// (imported from Python) and the embedding library (the interpreter started
// inside a visatec program for a graph's `python:` files).
#include <pybind11/pybind11.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "visatec/engine/params.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/value.hpp"

namespace visatec::python {

namespace py = pybind11;

// Everything the module offers (module.cpp), its value types (values.cpp) and
// its node classes (python_node.cpp).
void define_module(py::module_& m);
void define_values(py::module_& m);
void define_node_support(py::module_& m);

// A value as Python sees it: an image is a read-only NumPy array sharing the
// cv::Mat's buffer, a pose a (6,) array, the formats objects of the module;
// types without a Python form stay opaque `visatec.Value`s.
py::object to_python(const Value& value);
// A Python object as a value of the registered type `type` (kAnyType: guessed
// from the object). Throws std::invalid_argument saying why not.
Value from_python(py::handle object, std::string_view type);

ParamValue param_from_python(py::handle object);
py::object param_to_python(const ParamValue& value);

// The contract of a Python node class (a subclass of visatec.Node), with a
// factory making nodes of it. The class is borrowed: whoever holds the
// contract keeps the class alive. Throws RegistryError "FILE:LINE: class
// NAME: why" for a broken contract.
NodeSpec node_spec_from_class(py::handle cls, const Registry& registry);

// The PythonNodeLoader (python_nodes.hpp): imports the file once per process
// and registers its node classes.
void load_python_file(Registry& registry, const std::filesystem::path& file);

}  // namespace visatec::python
