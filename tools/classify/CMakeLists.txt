# visatec-classify-experiments: the seed's hypersphere-neuron experiments
# (3.1.4: Iris table 3.1, the two spirals of fig. 3.3, PCA object classes of
# figs. 3.4-3.6) as one command: a Markdown table and PNG decision maps.
file(GLOB CLASSIFY_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(visatec-classify-experiments ${CLASSIFY_TOOL_SOURCES})
target_link_libraries(visatec-classify-experiments PRIVATE visatec_classify visatec_sim CLI11::CLI11
  opencv_core opencv_imgproc opencv_imgcodecs TBB::tbb)
target_compile_definitions(visatec-classify-experiments PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(visatec-classify-experiments PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-classify-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
