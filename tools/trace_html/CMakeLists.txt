# The HTML trace page (`visatec trace html`): a tool over the engine's Trace,
# kept out of the engine. Static: only the CLI and its tests use it.
add_library(visatec_trace_html STATIC trace_html.cpp)
target_include_directories(visatec_trace_html PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(visatec_trace_html PUBLIC visatec_engine PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(visatec_trace_html PRIVATE -Wall -Wextra -Wpedantic)
