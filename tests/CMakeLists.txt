# Catch2 tests, one executable per area. Each links tests/main.cpp.
include(Catch)
add_library(visatec_test_main STATIC main.cpp)
target_link_libraries(visatec_test_main PUBLIC Catch2::Catch2)

# visatec_test(NAME SOURCES... LIBS ...)
function(visatec_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE visatec_test_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VISATEC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(process)
add_subdirectory(plot)
add_subdirectory(engine)
add_subdirectory(features)
add_subdirectory(sim)
add_subdirectory(robot)
add_subdirectory(servo)
add_subdirectory(pipelines)
