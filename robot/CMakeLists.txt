# robot/: one robot interface, backends sim, tcp and serial, and the simulated controller.
file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_robot SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_formats
  PRIVATE_DEPS spdlog::spdlog Threads::Threads)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
