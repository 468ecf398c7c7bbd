# visatec-demonstrator-experiments: the experiments of the demonstrator (seed
# 6.4.4, figs. 6.18-6.21: random starts over five estimator configurations and
# one algorithm made to fail) by running `visatec run pipelines/demonstrator.yaml`
# as child processes, and the noise experiment of 4.5.1-4.5.3 (figs. 4.17,
# 4.19, 4.21) on the libraries. Out of CI: minutes of POV-Ray renders.
add_executable(visatec-demonstrator-experiments main.cpp runs.cpp noise.cpp)
target_link_libraries(visatec-demonstrator-experiments PRIVATE visatec_fusion visatec_knowledge visatec_pose visatec_plot visatec_silhouette
  visatec_support CLI11::CLI11 opencv_core opencv_imgcodecs spdlog::spdlog Threads::Threads)
target_compile_definitions(visatec-demonstrator-experiments PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VISATEC_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(visatec-demonstrator-experiments PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-demonstrator-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
