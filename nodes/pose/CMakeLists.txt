visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_pose SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_core opencv_imgproc
  PRIVATE_DEPS spdlog::spdlog)
visatec_library(visatec_pose_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_pose
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
