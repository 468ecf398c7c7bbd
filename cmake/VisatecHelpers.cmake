# visatec_library(NAME SOURCES... [DEPS ...]) builds lib<NAME>.so with the area's
# public headers in include/ and the project's warning set.
function(visatec_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} SHARED ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(${name} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  set_property(GLOBAL APPEND PROPERTY VISATEC_INSTALLED_LIBRARIES ${name})
endfunction()

# visatec_area_sources(ALGORITHMS NODES): a node area's sources (src/*.cpp)
# split by the naming rule: src/<type_name>_node.cpp (node type area.TypeName)
# and src/register_<area>_nodes.cpp are the node adapters, built into
# visatec_<area>_nodes; everything else is the area's algorithms, built into
# visatec_<area>, which does not link the engine.
function(visatec_area_sources algorithms nodes)
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  set(node_sources ${all})
  set(rule "(_node|/register_[a-z0-9_]+_nodes)\\.cpp$")
  list(FILTER node_sources INCLUDE REGEX "${rule}")
  list(FILTER all EXCLUDE REGEX "${rule}")
  set(${algorithms} ${all} PARENT_SCOPE)
  set(${nodes} ${node_sources} PARENT_SCOPE)
endfunction()
