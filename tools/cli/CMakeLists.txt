# The `visatec` program. CLI11 parses the command line: subcommands, --help on
# each, typed options and clear usage errors, which hand-written parsing would
# have to reimplement. It links the engine only: the node areas are modules it
# knows from their manifests and loads when a graph needs them, and
# `sim render` is a helper library loaded for that command alone, so starting
# the program loads no OpenCV imgcodecs/videoio nor their dependency trees.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(visatec ${CLI_SOURCES})
target_link_libraries(visatec PRIVATE visatec_engine visatec_robot visatec_trace_html
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json TBB::tbb ${CMAKE_DL_LIBS})
target_compile_definitions(visatec PRIVATE VISATEC_VERSION="${PROJECT_VERSION}"
  VISATEC_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
target_compile_options(visatec PRIVATE -Wall -Wextra)
install(TARGETS visatec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# lib/visatec/visatec_sim_render.so: `visatec sim render`.
add_library(visatec_sim_render MODULE sim_render/sim_render.cpp)
target_link_libraries(visatec_sim_render PRIVATE visatec_engine visatec_sim opencv_imgcodecs spdlog::spdlog)
set_target_properties(visatec_sim_render PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/visatec INSTALL_RPATH "$ORIGIN/..")
target_compile_options(visatec_sim_render PRIVATE -Wall -Wextra)
install(TARGETS visatec_sim_render LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/visatec)

# Building the program builds what it loads.
add_dependencies(visatec visatec_modules visatec_sim_render visatec_python)
