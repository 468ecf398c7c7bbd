visatec_test(visatec_fusion_tests
  SOURCES test_multi_cue.cpp test_pose_history.cpp test_experiment_aids.cpp
  LIBS visatec_fusion visatec_knowledge visatec_pose)
