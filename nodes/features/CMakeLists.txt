visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_features
  SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_imgproc PkgConfig::FFTW3 Eigen3::Eigen
  PRIVATE_DEPS spdlog::spdlog nlohmann_json::nlohmann_json)
visatec_library(visatec_features_nodes
  SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_features
  PRIVATE_DEPS visatec_image spdlog::spdlog nlohmann_json::nlohmann_json)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The scene tensor's per-lane square roots vectorise only without errno (nothing
# here reads errno after a math call).
set_source_files_properties(src/scene_tensor_singular_values.cpp src/scene_tensor_features.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
