file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_servo SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_engine visatec_pose opencv_core
  PRIVATE_DEPS visatec_plot spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
