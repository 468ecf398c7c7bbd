# visatec-silhouette-experiments: the seed's experiment of 4.4.5-4.4.6 (fig.
# 4.16) for silhouette.Pose's algorithm, and its robustness. Out of CI: it
# renders some 550 views (cached in the output folder).
add_executable(visatec-silhouette-experiments main.cpp)
target_link_libraries(visatec-silhouette-experiments PRIVATE visatec_silhouette visatec_knowledge visatec_sim visatec_plot
  visatec_support CLI11::CLI11 opencv_core opencv_imgcodecs)
target_compile_definitions(visatec-silhouette-experiments PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(visatec-silhouette-experiments PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-silhouette-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
