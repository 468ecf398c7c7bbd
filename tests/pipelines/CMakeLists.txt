# End-to-end runs of the shipped pipelines through the `visatec` program.
file(GLOB PIPELINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_pipeline_tests SOURCES ${PIPELINE_TEST_SOURCES} LIBS visatec_engine visatec_support
  visatec_builtin_nodes nlohmann_json::nlohmann_json)
add_dependencies(visatec_pipeline_tests visatec visatec-robot-soak)
target_compile_definitions(visatec_pipeline_tests PRIVATE VISATEC_CLI="$<TARGET_FILE:visatec>"
  VISATEC_ROBOT_SOAK="$<TARGET_FILE:visatec-robot-soak>")
