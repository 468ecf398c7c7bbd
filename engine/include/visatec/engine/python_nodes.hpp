#pragma once
// Node types written in Python: a graph names its Python files under
// `python:` (beside `plugins:`), and each file's node classes become node
// types of the registry (python/README.md describes the classes).
//
// The engine itself never links the interpreter, so a program whose graphs
// have no `python:` section starts as fast as before. The first Python file
// loads the embedding library (lib/visatec/visatec_python.so beside the
// engine's library), which starts the interpreter. Inside a Python process
// the `visatec` extension module installs its own loader when it is imported,
// so the interpreter that imported it runs the nodes.
#include <filesystem>

namespace visatec {

class Registry;

// Registers the node classes of one Python file; throws RegistryError naming
// the file (and the class and its line for a broken contract).
using PythonNodeLoader = void (*)(Registry& registry, const std::filesystem::path& file);

// Process-wide, as the interpreter is: the one loader of Python files.
void set_python_node_loader(PythonNodeLoader loader);

// Loads `file`'s node types into `registry` through the installed loader, or
// first loads the embedding library. Throws RegistryError.
void load_python_nodes(Registry& registry, const std::filesystem::path& file);

// The embedding library's entry point: installs its loader (starting the
// interpreter when none runs). Returns 0, or the ABI version it was built for.
#define VISATEC_PYTHON_ENTRY_NAME "visatec_python_entry"

}  // namespace visatec
