file(GLOB VISATEC_ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
visatec_test(visatec_engine_tests SOURCES ${VISATEC_ENGINE_TEST_SOURCES}
  LIBS visatec_engine visatec_nodes_image TBB::tbb)
