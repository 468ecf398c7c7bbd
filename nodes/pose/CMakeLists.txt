# visatec_pose: the pose algorithms (2D moments, the seed's 6.4 error measures,
# hypotheses as JSON, the pose estimators over the knowledge base and their
# catalog pose_estimators()); visatec_pose_nodes: the pose nodes
# (module pose.so). pose.Overlay draws with the knowledge base's training views
# (knowledge::draw_hypotheses); the image codecs come with the nodes only.
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_pose SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats visatec_knowledge visatec_features visatec_cluster opencv_core opencv_imgproc
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog TBB::tbb)
visatec_library(visatec_pose_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_pose visatec_knowledge
  PRIVATE_DEPS visatec_image spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
