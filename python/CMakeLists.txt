# The `visatec` Python module and Python node types, with pybind11 (Debian's
# pybind11-dev, header-only). The same code builds twice:
# - the extension module build/python/visatec*.so, imported from Python
#   (PYTHONPATH=build/python); it never links libpython, as extension modules
#   must not;
# - lib/visatec/visatec_python.so, the embedded interpreter the engine loads
#   for the first `python:` file of a graph, so that the `visatec` program
#   links no libpython and graphs without Python start as fast as before.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose python3-numpy/-opencv/-matplotlib the module
  # and its tests use (a python3 earlier on PATH may lack them).
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 2.6 CONFIG REQUIRED)

add_library(visatec_python_core OBJECT src/values.cpp src/python_node.cpp src/module.cpp)
target_link_libraries(visatec_python_core PUBLIC pybind11::headers Python3::Module visatec_engine)
set_target_properties(visatec_python_core PROPERTIES CXX_VISIBILITY_PRESET hidden)
target_compile_options(visatec_python_core PRIVATE -Wall -Wextra)

pybind11_add_module(visatec_python_module MODULE NO_EXTRAS src/extension.cpp $<TARGET_OBJECTS:visatec_python_core>)
target_link_libraries(visatec_python_module PRIVATE visatec_engine)
set_target_properties(visatec_python_module PROPERTIES OUTPUT_NAME visatec
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  INSTALL_RPATH "$ORIGIN/../..")

add_library(visatec_python MODULE src/embedding.cpp $<TARGET_OBJECTS:visatec_python_core>)
target_link_libraries(visatec_python PRIVATE pybind11::embed visatec_engine)
set_target_properties(visatec_python PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/visatec INSTALL_RPATH "$ORIGIN/..")

# Debian's place for modules of a local install: PREFIX/lib/python3.N/dist-packages.
set(VISATEC_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
install(TARGETS visatec_python_module LIBRARY DESTINATION ${VISATEC_PYTHON_INSTALL_DIR})
install(TARGETS visatec_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/visatec)
add_custom_target(visatec_python_all DEPENDS visatec_python_module visatec_python)
set(VISATEC_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
