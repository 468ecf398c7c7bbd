# cmake --install: headers, libraries, the CLI and a CMake package, so that out
# of tree `find_package(visatec)` + `visatec_add_plugin(NAME SOURCES...)` works.
include(CMakePackageConfigHelpers)
# Every visatec_library() target: visatec_formats, visatec_support,
# visatec_engine, visatec_plot, the area libraries.
get_property(_visatec_libraries GLOBAL PROPERTY VISATEC_INSTALLED_LIBRARIES)
install(TARGETS ${_visatec_libraries} EXPORT visatecTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(VISATEC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/visatec)
install(EXPORT visatecTargets NAMESPACE visatec:: DESTINATION ${VISATEC_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/visatecConfig.cmake.in
  ${PROJECT_BINARY_DIR}/visatecConfig.cmake INSTALL_DESTINATION ${VISATEC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/visatecConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/visatecConfig.cmake ${PROJECT_BINARY_DIR}/visatecConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/VisatecPlugin.cmake DESTINATION ${VISATEC_CMAKE_DIR})
