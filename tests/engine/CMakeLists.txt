visatec_add_plugin(visatec_test_nodes plugin/test_nodes_plugin.cpp)
visatec_add_plugin(visatec_review_failing_plugin NO_MANIFEST plugin/review_failing_plugin.cpp)
visatec_add_plugin(visatec_type_collision_plugin NO_MANIFEST plugin/type_collision_plugin.cpp)

file(GLOB VISATEC_ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_engine_tests SOURCES ${VISATEC_ENGINE_TEST_SOURCES}
  LIBS visatec_engine visatec_support visatec_trace_html visatec_image_nodes visatec_builtin_nodes TBB::tbb
       nlohmann_json::nlohmann_json opencv_imgcodecs)
add_dependencies(visatec_engine_tests visatec visatec_test_nodes visatec_review_failing_plugin
  visatec_type_collision_plugin)
target_compile_definitions(visatec_engine_tests PRIVATE
  VISATEC_TEST_PLUGIN="$<TARGET_FILE:visatec_test_nodes>" VISATEC_CLI="$<TARGET_FILE:visatec>"
  VISATEC_REVIEW_FAILING_PLUGIN="$<TARGET_FILE:visatec_review_failing_plugin>"
  VISATEC_COLLISION_PLUGIN="$<TARGET_FILE:visatec_type_collision_plugin>"
  VISATEC_MODULE_DIR="${PROJECT_BINARY_DIR}/lib/visatec/modules")

# The out-of-tree plugin: install visatec to a scratch prefix, build the sample
# plugin against it with find_package(visatec), and run it in a graph. The
# out-of-tree builds get this build's compiler and flags: against sanitized
# libraries a program links only with the same sanitizer runtime.
string(JOIN " " out_of_tree_cxx_flags ${CMAKE_CXX_FLAGS} ${VISATEC_SANITIZER_COMPILE_FLAGS})
string(JOIN " " out_of_tree_exe_link_flags ${CMAKE_EXE_LINKER_FLAGS} ${VISATEC_SANITIZER_LINK_FLAGS})
string(JOIN " " out_of_tree_module_link_flags ${CMAKE_MODULE_LINKER_FLAGS} ${VISATEC_SANITIZER_LINK_FLAGS})
add_test(NAME plugin_out_of_tree
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          "-DCXX_FLAGS=${out_of_tree_cxx_flags}" "-DEXE_LINKER_FLAGS=${out_of_tree_exe_link_flags}"
          "-DMODULE_LINKER_FLAGS=${out_of_tree_module_link_flags}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/run_out_of_tree.cmake)
set_tests_properties(plugin_out_of_tree PROPERTIES TIMEOUT 600)
