# The fuzz targets (tools/fuzz/targets/NAME.cpp) and what each links; read by
# tools/fuzz/CMakeLists.txt (libFuzzer binaries, VISATEC_FUZZ=ON) and by
# tests/fuzz/CMakeLists.txt (the ordinary replay tests).
set(VISATEC_FUZZ_TARGETS graph_validate)
set(VISATEC_FUZZ_LIBS_graph_validate visatec_engine visatec_builtin_nodes)
