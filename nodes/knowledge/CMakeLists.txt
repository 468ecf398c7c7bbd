# knowledge: the object knowledge base (seed 6.1.2, 4.3.1, 5.4): the half-sphere
# view grid, training by rendering the views in the sim, the BOP-layout base on
# disk, versioned estimator databases, the TrainableEstimator interface and the
# reference nearest-view estimator. visatec_knowledge needs no engine;
# visatec_knowledge_nodes holds the nodes (module knowledge.so).
# yaml-cpp writes and reads knowledge.yaml (the engine's own YAML library,
# so nothing new); nlohmann-json the BOP JSON files.
set(KNOWLEDGE_SOURCES
  src/contact_sheet.cpp src/database_file.cpp src/knowledge_base.cpp src/nearest_view_estimator.cpp
  src/progress_bar.cpp src/render_views.cpp src/sim_objects.cpp src/training.cpp src/view_grid.cpp)
visatec_library(visatec_knowledge SOURCES ${KNOWLEDGE_SOURCES}
  PUBLIC_DEPS visatec_formats visatec_sim opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

visatec_library(visatec_knowledge_nodes
  SOURCES src/register_knowledge_nodes.cpp src/train_node.cpp src/estimate_node.cpp
  PUBLIC_DEPS visatec_engine visatec_knowledge)
