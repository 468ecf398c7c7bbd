# The layers below every area: visatec_formats (value formats, OpenCV core and
# Eigen only) and visatec_support (running programs), then visatec_engine:
# node contracts, the registry, plugins and modules, the graph builder and its
# YAML front end, the oneTBB scheduler and tracing. yaml-cpp is private: no
# public header names it, so plugins need none of it.
add_subdirectory(formats)
add_subdirectory(support)

file(GLOB_RECURSE VISATEC_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
visatec_library(visatec_engine
  SOURCES ${VISATEC_ENGINE_SOURCES}
  PUBLIC_DEPS visatec_formats opencv_core Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp TBB::tbb spdlog::spdlog nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} Threads::Threads)
add_library(visatec::engine ALIAS visatec_engine)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
