# visatec-repeatability: the seed's repeatability test (2.8.1, figs. 2.37/2.38)
# as one command: CSV, gnuplot data and PNG plots.
add_executable(visatec-repeatability main.cpp repeatability_detectors.cpp repeatability_report.cpp)
target_link_libraries(visatec-repeatability PRIVATE visatec_features visatec_plot CLI11::CLI11 spdlog::spdlog
  opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_options(visatec-repeatability PRIVATE -Wall -Wextra)
install(TARGETS visatec-repeatability RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
