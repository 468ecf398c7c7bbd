visatec_test(visatec_silhouette_tests
  SOURCES test_twist_transforms.cpp test_surface_model.cpp test_point_line_pose.cpp test_silhouette_pose.cpp
    test_model_silhouette.cpp
    test_silhouette_nodes.cpp
  LIBS visatec_silhouette visatec_builtin_nodes visatec_knowledge visatec_sim opencv_imgproc opencv_imgcodecs)
