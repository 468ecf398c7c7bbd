# fusion: multi-cue integration (seed 4.5): the hypotheses of all estimators in
# one confidence-weighted mean-shift (between algorithms, 4.5.2) and past views'
# estimates moved to the current camera with a forget factor (over views,
# 4.5.3). visatec_fusion needs no engine; visatec_fusion_nodes holds
# fusion.MultiCue (module fusion.so).
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_fusion SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats visatec_cluster
  PRIVATE_DEPS visatec_knowledge)
visatec_library(visatec_fusion_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_fusion)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
