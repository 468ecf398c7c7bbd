# libFuzzer targets (README.md here; run-fuzzers.sh builds and runs them). The
# project is built with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); only these binaries link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VISATEC_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
foreach(target IN LISTS VISATEC_FUZZ_TARGETS)
  add_executable(visatec-fuzz-${target} targets/${target}.cpp)
  target_link_libraries(visatec-fuzz-${target} PRIVATE ${VISATEC_FUZZ_LIBS_${target}})
  target_compile_definitions(visatec-fuzz-${target} PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(visatec-fuzz-${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(visatec-fuzz-seeds write_seeds.cpp seed_corpus.cpp)
