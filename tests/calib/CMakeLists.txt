# Camera and hand-eye calibration: the algorithms and the calib nodes, on
# rendered boards (the POV-Ray virtual camera) and OpenCV's sample boards.
file(GLOB CALIB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_calib_tests SOURCES ${CALIB_TEST_SOURCES}
  LIBS visatec_sim visatec_support visatec_calib visatec_calib_nodes opencv_imgproc opencv_imgcodecs opencv_calib3d)
# test_calibrate_camera_pipeline.cpp runs the `visatec` program.
if(TARGET visatec)
  add_dependencies(visatec_calib_tests visatec)
endif()
