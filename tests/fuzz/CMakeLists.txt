# The fuzz targets built as ordinary programs (no libFuzzer) that replay every
# input that once failed (regressions/<target>/), or the seed corpus's small
# files while there are none (tools/fuzz/replay_main.cpp).
include(${PROJECT_SOURCE_DIR}/tools/fuzz/targets.cmake)
add_library(visatec_fuzz_replay_main STATIC ${PROJECT_SOURCE_DIR}/tools/fuzz/replay_main.cpp
  ${PROJECT_SOURCE_DIR}/tools/fuzz/seed_corpus.cpp)
target_link_libraries(visatec_fuzz_replay_main PRIVATE visatec_formats)
foreach(target IN LISTS VISATEC_FUZZ_TARGETS)
  add_executable(visatec_fuzz_replay_${target} ${PROJECT_SOURCE_DIR}/tools/fuzz/targets/${target}.cpp)
  target_link_libraries(visatec_fuzz_replay_${target} PRIVATE visatec_fuzz_replay_main ${VISATEC_FUZZ_LIBS_${target}})
  target_compile_definitions(visatec_fuzz_replay_${target} PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_replay_${target}
    COMMAND visatec_fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}
            ${PROJECT_SOURCE_DIR}/tools/fuzz/seeds/${target}.txt ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT ${VISATEC_TEST_TIMEOUT})
endforeach()
