# visatec_add_plugin(NAME [NO_MANIFEST] SOURCES...): a shared library that
# `visatec run --plugin` and a graph's `plugins:` list can load. Links the
# engine; add more with target_link_libraries(NAME PRIVATE ...).
#
# After each link, visatec-manifest writes the plugin's manifest beside it
# (libNAME.so -> libNAME.json): its node types and value types with their
# contracts, so that `visatec nodes`, `validate` and `graph` know them without
# loading the library, and `run` loads it only when a graph uses one of them.
# Install the manifest beside the library (visatec_install_plugin does both).
# NO_MANIFEST: the library is loaded whenever it is named, as without manifest.
function(visatec_add_plugin name)
  cmake_parse_arguments(ARG "NO_MANIFEST" "" "" ${ARGN})
  add_library(${name} MODULE ${ARG_UNPARSED_ARGUMENTS})
  if(TARGET visatec::visatec_engine)
    target_link_libraries(${name} PRIVATE visatec::visatec_engine)
  else()
    target_link_libraries(${name} PRIVATE visatec_engine)
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden)
  if(NOT ARG_NO_MANIFEST)
    visatec_plugin_manifest(${name})
  endif()
endfunction()

# visatec_plugin_manifest(TARGET): writes TARGET's manifest beside it after each link.
function(visatec_plugin_manifest target)
  if(TARGET visatec::visatec-manifest)
    set(tool visatec::visatec-manifest)
  else()
    set(tool visatec-manifest)  # in the visatec tree
    add_dependencies(${target} visatec-manifest)
  endif()
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND $<TARGET_FILE:${tool}> $<TARGET_FILE:${target}>
    COMMENT "Writing the manifest of ${target}" VERBATIM)
endfunction()

# visatec_install_plugin(NAME DESTINATION DIR): installs the plugin and its manifest.
function(visatec_install_plugin name)
  cmake_parse_arguments(ARG "" "DESTINATION" "" ${ARGN})
  install(TARGETS ${name} LIBRARY DESTINATION ${ARG_DESTINATION})
  install(FILES "$<TARGET_FILE_DIR:${name}>/$<TARGET_FILE_PREFIX:${name}>$<TARGET_FILE_BASE_NAME:${name}>.json"
          DESTINATION ${ARG_DESTINATION})
endfunction()
