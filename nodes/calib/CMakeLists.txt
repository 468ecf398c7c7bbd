visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_calib
  SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_calib3d opencv_imgproc
  PRIVATE_DEPS spdlog::spdlog)
visatec_library(visatec_calib_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_calib
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
