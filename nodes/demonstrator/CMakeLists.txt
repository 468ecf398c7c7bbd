# demonstrator: the supervisor of the VISATEC demonstrator (seed 6.1.3, 6.2.1),
# states 1-4 driven by fused 6-DOF hypotheses toward the knowledge base's
# optimal view. visatec_demonstrator needs no engine; visatec_demonstrator_nodes
# holds demonstrator.Supervisor and demonstrator.Log (module demonstrator.so).
# Its own area so that the servo module stays free of the knowledge base (and
# of the image codecs that come with it).
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_demonstrator SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats visatec_servo
  PRIVATE_DEPS visatec_knowledge)
visatec_library(visatec_demonstrator_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_demonstrator
  PRIVATE_DEPS visatec_knowledge visatec_plot spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
