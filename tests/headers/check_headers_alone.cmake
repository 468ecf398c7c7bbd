# Compiles every public header of the lower layers alone (twice in one file, so
# a missing include guard shows too) with only the include roots its layer may
# use, and fails when one does not compile or pulls in oneTBB or yaml-cpp.
# Those live in /usr/include on Debian, reachable whatever -I says, so the
# check reads the headers the compiler opened (-H). Not a -MD depfile: clang
# lists there every header a __has_include found, and libstdc++'s c++config.h
# asks __has_include(<tbb/tbb.h>) in every translation unit.
#
# registry.hpp, plugin.hpp, graph_loader.hpp and testing/node_harness.hpp (which
# includes registry.hpp) are left out while registry.hpp still includes
# yaml-cpp/yaml.h.
#
# -DCXX=compiler -DWORK=scratch dir -DTHIRD_PARTY="dir|dir" (OpenCV core, Eigen)
# -DFORMATS= -DSUPPORT= -DENGINE= -DPLOT= (include roots)
cmake_minimum_required(VERSION 3.22)
string(REPLACE "|" ";" third_party "${THIRD_PARTY}")
set(excluded visatec/engine/registry.hpp visatec/engine/plugin.hpp visatec/engine/graph_loader.hpp
    visatec/engine/testing/node_harness.hpp)
set(forbidden "/(oneapi/)?tbb/|/tbb\\.h|/yaml-cpp/")
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

set(failures "")
set(checked 0)
# check(ROOT INCLUDE_ROOTS...): every header under ROOT with the given roots only.
function(check root)
  set(flags "")
  foreach(dir IN LISTS ARGN)
    list(APPEND flags "-I${dir}")
  endforeach()
  foreach(dir IN LISTS third_party)
    list(APPEND flags "-isystem" "${dir}")
  endforeach()
  file(GLOB_RECURSE headers RELATIVE ${root} ${root}/*.hpp)
  list(SORT headers)
  foreach(header IN LISTS headers)
    if(header IN_LIST excluded)
      continue()
    endif()
    string(MAKE_C_IDENTIFIER "${header}" stem)
    file(WRITE ${WORK}/${stem}.cpp "#include \"${header}\"\n#include \"${header}\"\n")
    execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -Wall -Wextra -Wpedantic -H ${flags}
                            ${WORK}/${stem}.cpp
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    math(EXPR checked "${checked} + 1")
    # -H writes one ". path" line (a dot per include depth) to stderr for each
    # header opened; gcc then lists the headers without include guards.
    string(REGEX REPLACE "Multiple include guards may be useful for:.*" "" err "${err}")
    string(REGEX MATCHALL "(^|\n)\\.+ [^\n]*" opened "${err}")
    string(REGEX REPLACE "(^|\n)\\.+ [^\n]*" "" diagnostics "${err}")
    string(STRIP "${diagnostics}" diagnostics)
    if(NOT rc EQUAL 0)
      string(APPEND failures "\n${header} does not compile alone with ${ARGN}:\n${out}${diagnostics}")
      continue()
    endif()
    if(diagnostics)
      message(WARNING "${header}:\n${diagnostics}")
    endif()
    string(REGEX MATCHALL "[^ \n]*(${forbidden})[^ \n]*" bad "${opened}")
    if(bad)
      list(REMOVE_DUPLICATES bad)
      list(LENGTH bad count)
      list(GET bad 0 first)
      string(APPEND failures "\n${header} includes ${first} (${count} such headers in all)")
    endif()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
  set(checked ${checked} PARENT_SCOPE)
endfunction()

check(${FORMATS} ${FORMATS})
check(${SUPPORT} ${SUPPORT})
check(${PLOT} ${PLOT})
check(${ENGINE} ${ENGINE} ${FORMATS})
if(failures)
  message(FATAL_ERROR "public headers that do not stand alone:${failures}")
endif()
message(STATUS "${checked} public headers compile alone without oneTBB or yaml-cpp")
