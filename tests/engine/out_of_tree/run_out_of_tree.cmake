# Installs visatec into a scratch prefix, builds nodes/sample_plugin against it
# with find_package(visatec), and runs the plugin in a graph with the
# installed CLI; builds a program that links visatec::visatec_formats only.
# Any failing step fails the test.
# -DCXX_COMPILER= -DCXX_FLAGS= -DEXE_LINKER_FLAGS= -DMODULE_LINKER_FLAGS=: the
# installed build's compiler and flags (a sanitizer's among them).
set(work ${BINARY_DIR}/out_of_tree)
file(REMOVE_RECURSE ${work})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()
step(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${work}/prefix)
set(toolchain "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}" "-DCMAKE_MODULE_LINKER_FLAGS=${MODULE_LINKER_FLAGS}")
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/nodes/sample_plugin -B ${work}/build -G ${GENERATOR}
     -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_BUILD_TYPE=Release ${toolchain})
step(${CMAKE_COMMAND} --build ${work}/build)
set(plugin ${work}/build/libvisatec_sample_plugin.so)
if(NOT EXISTS ${work}/build/libvisatec_sample_plugin.json)
  message(FATAL_ERROR "visatec_add_plugin wrote no manifest beside the plugin")
endif()
foreach(area image features camera calib robot pose servo)
  if(NOT EXISTS ${work}/prefix/lib/visatec/modules/${area}.so OR NOT EXISTS ${work}/prefix/lib/visatec/modules/${area}.json)
    message(FATAL_ERROR "the ${area} module or its manifest is not installed")
  endif()
endforeach()
step(${work}/prefix/bin/visatec nodes sample.Invert --plugin ${plugin})
if(NOT step_output MATCHES "sample.Invert")
  message(FATAL_ERROR "the installed visatec does not list the plugin's node:\n${step_output}")
endif()
step(${work}/prefix/bin/visatec run ${SOURCE_DIR}/tests/engine/out_of_tree/sample_graph.yaml
     --plugin ${plugin} --set output=${work}/images)
if(NOT EXISTS ${work}/images/inverted_0.png)
  message(FATAL_ERROR "the graph with the out-of-tree plugin wrote no image")
endif()
# An algorithm library's use: visatec::visatec_formats alone.
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/engine/out_of_tree/formats_only -B ${work}/formats_only -G ${GENERATOR}
     -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_BUILD_TYPE=Release ${toolchain})
step(${CMAKE_COMMAND} --build ${work}/formats_only)
step(${work}/formats_only/formats_only)
if(NOT step_output MATCHES "^\\[0.1, 0.2, 0.5, 0, 0, 0\\] 319.5 239.5")
  message(FATAL_ERROR "the formats-only program printed:\n${step_output}")
endif()
message(STATUS "out-of-tree plugin built, loaded and run; formats-only program built and run")
