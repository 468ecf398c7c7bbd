file(GLOB VISATEC_IMAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_nodes_image
  SOURCES ${VISATEC_IMAGE_SOURCES}
  PUBLIC_DEPS visatec_engine opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
