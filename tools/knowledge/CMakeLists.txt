# visatec-knowledge-experiments: trains the power socket on the seed's grid and
# evaluates the reference estimator on the views half-way between training
# views (seed 4.2.3, fig. 4.9). Out of CI: it renders a few hundred views.
add_executable(visatec-knowledge-experiments main.cpp)
target_link_libraries(visatec-knowledge-experiments PRIVATE visatec_knowledge visatec_pose visatec_plot visatec_support CLI11::CLI11
  opencv_core opencv_imgcodecs spdlog::spdlog)
target_compile_definitions(visatec-knowledge-experiments PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(visatec-knowledge-experiments PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-knowledge-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
