# visatec-pose-experiments: every trainable pose estimator of the catalog on the
# seed's half-way views (4.2.3, fig. 4.9), the robustness sets (6.3), three
# sockets in one image, an empty image, and the optimal view (6.1.2). Out of
# CI: it renders a few hundred views (cached in its output folder).
add_executable(visatec-pose-experiments main.cpp)
target_link_libraries(visatec-pose-experiments PRIVATE visatec_knowledge visatec_pose visatec_plot visatec_support CLI11::CLI11
  opencv_core opencv_imgcodecs spdlog::spdlog)
target_compile_definitions(visatec-pose-experiments PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(visatec-pose-experiments PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-pose-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
