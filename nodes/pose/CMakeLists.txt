# visatec_pose: the pose algorithms (2D moments, the seed's 6.4 error measures,
# hypotheses as JSON), which servo links; visatec_pose_nodes: the pose nodes
# (module pose.so). pose.Overlay reads the knowledge base's training views, so
# the knowledge library and image codecs come with the nodes only, and
# validating a graph whose servo module links visatec_pose loads no codecs.
visatec_library(visatec_pose
  SOURCES src/moments_2d.cpp src/pose_errors.cpp src/hypotheses_json.cpp
  PUBLIC_DEPS visatec_engine opencv_core opencv_imgproc
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)
visatec_library(visatec_pose_nodes
  SOURCES src/pose_nodes.cpp src/write_json_node.cpp src/overlay_node.cpp src/hypothesis_overlay.cpp
  PUBLIC_DEPS visatec_pose visatec_knowledge
  PRIVATE_DEPS visatec_nodes_image opencv_imgcodecs spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
