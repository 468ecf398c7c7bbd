# The `visatec` program. CLI11 parses the command line: subcommands, --help on
# each, typed options and clear usage errors, which hand-written parsing would
# have to reimplement.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(visatec ${CLI_SOURCES})
target_link_libraries(visatec PRIVATE visatec_engine visatec_builtin_nodes visatec_sim visatec_robot visatec_trace_html
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(visatec PRIVATE VISATEC_VERSION="${PROJECT_VERSION}")
target_compile_options(visatec PRIVATE -Wall -Wextra)
install(TARGETS visatec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
