file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SIM_TEST_SOURCES)
  visatec_test(visatec_sim_tests SOURCES ${SIM_TEST_SOURCES}
    LIBS visatec_sim visatec_support visatec_camera_nodes visatec_builtin_nodes opencv_imgproc opencv_imgcodecs opencv_calib3d)
endif()
# test_sim_cli.cpp runs the `visatec` program.
if(TARGET visatec_sim_tests AND TARGET visatec)
  add_dependencies(visatec_sim_tests visatec)
endif()
