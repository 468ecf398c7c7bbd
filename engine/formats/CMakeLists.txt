# visatec_formats: the value formats every area shares (Pose, CameraModel,
# Keypoints, RobotState/RobotCommand) and Value/VISATEC_VALUE_TYPE that name
# them. Publicly OpenCV core and Eigen only, no oneTBB or engine, so that
# algorithm libraries link it without the engine. Its own include root keeps
# engine headers out of reach of what links only this.
# CameraModel::read reads YAML with yaml-cpp (OpenCvYamlFile: OpenCV 4.6's own
# parser hangs on some malformed files), XML and JSON with cv::FileStorage;
# both privately, in the sources only.
file(GLOB VISATEC_FORMATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_formats
  SOURCES ${VISATEC_FORMATS_SOURCES}
  PUBLIC_DEPS opencv_core Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
# Under ThreadSanitizer visatec::parallel_for runs on oneTBB directly
# (src/parallel_for.cpp, include/visatec/engine/parallel_for.hpp say why);
# privately, and only then.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  target_link_libraries(visatec_formats PRIVATE TBB::tbb)
endif()
add_library(visatec::formats ALIAS visatec_formats)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
