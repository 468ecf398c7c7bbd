# visatec_cluster: weighted mean-shift clustering in spaces with periodic
# dimensions, for the pose estimators' votes and multi-cue integration (seed
# 4.2.2, 4.3.3, 4.5.1). Algorithms only: Eigen, no engine.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_cluster SOURCES ${SOURCES} PUBLIC_DEPS Eigen3::Eigen)
# `#pragma omp simd` on the mean-shift sums (SIMD only, no OpenMP runtime).
target_compile_options(visatec_cluster PRIVATE -fopenmp-simd)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
