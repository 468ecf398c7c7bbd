file(GLOB ROBOT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ROBOT_TEST_SOURCES)
  visatec_test(visatec_robot_tests SOURCES ${ROBOT_TEST_SOURCES}
    LIBS visatec_robot visatec_robot_nodes spdlog::spdlog)
  # test_robotd.cpp runs the `visatec robotd` executable.
  if(TARGET visatec)
    add_dependencies(visatec_robot_tests visatec)
  endif()
endif()
