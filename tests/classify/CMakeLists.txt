file(GLOB CLASSIFY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_classify_tests SOURCES ${CLASSIFY_TEST_SOURCES}
  LIBS visatec_classify visatec_classify_nodes)
