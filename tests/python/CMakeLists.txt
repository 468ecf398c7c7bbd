# The `visatec` Python module and Python nodes, driven from Python (unittest):
# each test_*.py is one ctest, run with the built module on PYTHONPATH.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR VISATEC_FUZZ)
  # Debian's python3 is not built with the sanitizers' runtimes, so it cannot
  # import a sanitized extension module (the embedding is still tested by the
  # C++ tests that open graphs with `python:` files). VISATEC_FUZZ instruments
  # through add_compile_options (top-level CMakeLists.txt), not CMAKE_CXX_FLAGS.
  message(STATUS "tests/python left out: python3 cannot import a sanitized module")
  return()
endif()
file(GLOB VISATEC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${VISATEC_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python_${name} COMMAND ${VISATEC_PYTHON_EXECUTABLE} ${test})
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 120 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VISATEC_CLI=$<TARGET_FILE:visatec>;VISATEC_SOURCE_DIR=${PROJECT_SOURCE_DIR};VISATEC_BINARY_DIR=${PROJECT_BINARY_DIR}")
endforeach()
