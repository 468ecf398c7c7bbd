file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_classify SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_engine Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
