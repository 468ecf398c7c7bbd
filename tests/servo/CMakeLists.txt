file(GLOB SERVO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_servo_tests SOURCES ${SERVO_TEST_SOURCES}
  LIBS visatec_pose visatec_servo visatec_servo_nodes visatec_builtin_nodes opencv_imgproc)
