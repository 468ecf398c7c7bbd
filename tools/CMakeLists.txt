add_subdirectory(cli)
if(VISATEC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
