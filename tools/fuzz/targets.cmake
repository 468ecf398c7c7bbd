# The fuzz targets (tools/fuzz/targets/NAME.cpp) and what each links; read by
# tools/fuzz/CMakeLists.txt (libFuzzer binaries, VISATEC_FUZZ=ON) and by
# tests/fuzz/CMakeLists.txt (the ordinary replay tests).
set(VISATEC_FUZZ_TARGETS graph_validate robot_protocol calibration_yaml json_readers knowledge_files)
set(VISATEC_FUZZ_LIBS_graph_validate visatec_engine visatec_builtin_nodes)
set(VISATEC_FUZZ_LIBS_robot_protocol visatec_robot spdlog::spdlog)
set(VISATEC_FUZZ_LIBS_calibration_yaml visatec_formats visatec_calib)
set(VISATEC_FUZZ_LIBS_json_readers visatec_features visatec_pose visatec_classify)
set(VISATEC_FUZZ_LIBS_knowledge_files visatec_knowledge visatec_pose opencv_imgcodecs)
