# knowledge: the object knowledge base (seed 6.1.2, 4.3.1, 5.4): the half-sphere
# view grid, training by rendering the views in the sim, the BOP-layout base on
# disk, versioned estimator databases, the TrainableEstimator interface, the
# reference nearest-view estimator and the hypotheses overlay. visatec_knowledge
# needs no engine; visatec_knowledge_nodes holds the nodes (module knowledge.so),
# which train and load every estimator of pose::pose_estimators().
# yaml-cpp writes and reads knowledge.yaml (the engine's own YAML library,
# so nothing new); nlohmann-json the BOP JSON files.
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_knowledge SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats visatec_sim opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
visatec_library(visatec_knowledge_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_knowledge visatec_pose
  PRIVATE_DEPS visatec_support spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
