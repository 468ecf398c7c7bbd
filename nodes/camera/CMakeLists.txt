# camera.Sim only: node adapters over visatec_sim (and visatec_calib for a hand-eye
# result file, visatec_knowledge for the sim objects' names), no algorithm library
# of its own.
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_camera_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_sim
  PRIVATE_DEPS visatec_calib visatec_knowledge spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
