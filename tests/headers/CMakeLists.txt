# Each public header of visatec_formats, visatec_support, visatec_plot and
# visatec_engine compiles alone, with only its layer's include roots, and
# without oneTBB or yaml-cpp (see check_headers_alone.cmake for the exceptions).
add_test(NAME public_headers_alone
  COMMAND ${CMAKE_COMMAND}
          -DCXX=${CMAKE_CXX_COMPILER}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/headers_alone
          "-DTHIRD_PARTY=$<JOIN:$<TARGET_PROPERTY:opencv_core,INTERFACE_INCLUDE_DIRECTORIES>;$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,|>"
          -DFORMATS=${PROJECT_SOURCE_DIR}/engine/formats/include
          -DSUPPORT=${PROJECT_SOURCE_DIR}/engine/support/include
          -DPLOT=${PROJECT_SOURCE_DIR}/nodes/plot/include
          -DENGINE=${PROJECT_SOURCE_DIR}/engine/include
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_headers_alone.cmake)
set_tests_properties(public_headers_alone PROPERTIES TIMEOUT 600)
