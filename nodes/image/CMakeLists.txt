visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_image SOURCES ${ALGORITHMS})
visatec_library(visatec_image_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_image opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
