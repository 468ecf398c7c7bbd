# visatec-bench: every speed goal as a Google Benchmark, each measured beside its
# baseline in the same run. One file per topic (bench_<topic>.cpp).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(visatec-bench ${BENCH_SOURCES})
target_link_libraries(visatec-bench PRIVATE benchmark::benchmark_main visatec_engine visatec_builtin_nodes
  visatec_image_nodes visatec_features visatec_features_nodes visatec_cluster visatec_pose visatec_fusion visatec_knowledge visatec_silhouette visatec_sim visatec_robot spdlog::spdlog TBB::tbb opencv_imgproc opencv_imgcodecs)
target_compile_definitions(visatec-bench PRIVATE VISATEC_SIM_SCENES_DIR="${PROJECT_SOURCE_DIR}/sim/scenes"
  VISATEC_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}" VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# BM_PythonChain loads the embedded interpreter.
add_dependencies(visatec-bench visatec_python)
