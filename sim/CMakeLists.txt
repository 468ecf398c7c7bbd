# sim/: the POV-Ray virtual camera.
file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_sim SOURCES ${SOURCES}
  PUBLIC_DEPS visatec_formats opencv_core opencv_imgproc opencv_calib3d
  PRIVATE_DEPS visatec_support spdlog::spdlog)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/visatec/scenes)
