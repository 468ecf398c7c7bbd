# visatec-manifest MODULE [-o FILE]: loads a module and writes its manifest
# (engine/include/visatec/engine/module_manifest.hpp). visatec_add_plugin() and
# visatec_add_module() run it after linking; it is installed and exported for
# plugins built out of tree.
add_executable(visatec-manifest main.cpp)
target_link_libraries(visatec-manifest PRIVATE visatec_engine)
target_compile_options(visatec-manifest PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS visatec-manifest EXPORT visatecTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
