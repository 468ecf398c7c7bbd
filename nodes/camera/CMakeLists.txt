# camera.Sim only: node adapters over visatec_sim, no algorithm library of its own.
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_camera_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_sim
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
