visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_servo SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_core
  PRIVATE_DEPS spdlog::spdlog)
visatec_library(visatec_servo_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_servo
  PRIVATE_DEPS visatec_plot spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
