file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_nodes_camera
  SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_engine visatec_sim
  PRIVATE_DEPS spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
