file(GLOB FEATURE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FEATURE_TEST_SOURCES)
  visatec_test(visatec_features_tests SOURCES ${FEATURE_TEST_SOURCES}
    LIBS visatec_features visatec_features_nodes visatec_builtin_nodes opencv_imgproc opencv_imgcodecs opencv_calib3d
    nlohmann_json::nlohmann_json)
endif()
