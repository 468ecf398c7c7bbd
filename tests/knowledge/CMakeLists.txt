visatec_test(visatec_knowledge_tests
  SOURCES test_view_grid.cpp test_knowledge_base.cpp test_database_file.cpp test_nearest_view.cpp
    test_knowledge_nodes.cpp test_view_coordinates.cpp
  LIBS visatec_knowledge visatec_builtin_nodes visatec_sim opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
