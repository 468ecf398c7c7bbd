file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_features
  SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_engine opencv_imgproc PkgConfig::FFTW3 Eigen3::Eigen
  PRIVATE_DEPS spdlog::spdlog nlohmann_json::nlohmann_json)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The scene tensor's per-lane square roots vectorise only without errno (nothing
# here reads errno after a math call).
set_source_files_properties(src/scene_tensor_singular_values.cpp src/scene_tensor_features.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
