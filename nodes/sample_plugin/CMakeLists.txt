# The sample plugin: a template for your own nodes. It builds inside the visatec
# tree and, unchanged, out of tree against an installed visatec:
#   cmake -S nodes/sample_plugin -B build-plugin -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-plugin
#   visatec run my_graph.yaml --plugin build-plugin/libvisatec_sample_plugin.so
# Beside the plugin, visatec_add_plugin writes its manifest
# (libvisatec_sample_plugin.json): visatec reads the node types from it and
# loads the library only when a graph uses one of them.
if(NOT PROJECT_NAME STREQUAL "visatec")
  cmake_minimum_required(VERSION 3.22)
  project(visatec_sample_plugin LANGUAGES CXX)
  find_package(visatec REQUIRED)
endif()
visatec_add_plugin(visatec_sample_plugin src/invert_node.cpp)
