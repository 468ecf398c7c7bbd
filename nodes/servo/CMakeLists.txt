visatec_area_sources(ALGORITHMS NODES)
# The supervisor of states 1-4 uses the knowledge base's half-sphere views
# (and its node reads the optimal view from the base).
visatec_library(visatec_servo SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_core
  PRIVATE_DEPS visatec_knowledge spdlog::spdlog)
visatec_library(visatec_servo_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_servo
  PRIVATE_DEPS visatec_knowledge visatec_plot spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
