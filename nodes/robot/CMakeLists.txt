# robot.Robot only: a node adapter over visatec_robot (robot/).
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_robot_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_robot
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
