# visatec_add_plugin(NAME SOURCES...): a shared library that `visatec run
# --plugin` and a graph's `plugins:` list can load. Links the engine; add more
# with target_link_libraries(NAME PRIVATE ...).
function(visatec_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  if(TARGET visatec::visatec_engine)
    target_link_libraries(${name} PRIVATE visatec::visatec_engine)
  else()
    target_link_libraries(${name} PRIVATE visatec_engine)
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden)
endfunction()
