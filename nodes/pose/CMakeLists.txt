file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_pose SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_engine visatec_knowledge opencv_core opencv_imgproc
  PRIVATE_DEPS visatec_nodes_image opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
