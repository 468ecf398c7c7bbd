visatec_test(visatec_pose_tests SOURCES test_pose_errors.cpp test_hypotheses_json.cpp
  LIBS visatec_pose visatec_builtin_nodes nlohmann_json::nlohmann_json)
