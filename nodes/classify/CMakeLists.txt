visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_classify SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
visatec_library(visatec_classify_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_classify
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
