cmake_minimum_required(VERSION 3.22)
project(visatec VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
# Executables in <build>/bin, libraries in <build>/lib, so tools find plugins and
# shared libraries the same way in the build tree and after install.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH "${PROJECT_BINARY_DIR}/lib")

# A library records only the shared libraries it uses (DT_NEEDED), whatever
# the compiler's default (Debian's gcc links --as-needed, clang does not): a
# module's transitive link interface names libraries such as OpenCV's image
# codecs that `visatec validate` must not map (tests/engine/test_modules.cpp).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_link_options(LINKER:--as-needed)
endif()

option(VISATEC_BUILD_TESTS "Build the Catch2 tests" ON)
option(VISATEC_BUILD_BENCHMARKS "Build visatec-bench (Google Benchmark)" ON)
# libFuzzer targets (tools/fuzz/README.md): clang only; the whole project is
# then instrumented for coverage, ASan and UBSan. The asan preset turns it on
# (CMakePresets.json), so that one build runs the ctest suite and the fuzzers.
option(VISATEC_FUZZ "Build the libFuzzer targets (clang; tools/fuzz)" OFF)
# VISATEC_SANITIZER_*_FLAGS: also what tests/engine's out-of-tree build passes
# on, so a program it links against these libraries resolves their runtime.
set(VISATEC_SANITIZER_COMPILE_FLAGS "")
set(VISATEC_SANITIZER_LINK_FLAGS "")
if(VISATEC_FUZZ)
  set(VISATEC_SANITIZER_COMPILE_FLAGS -fsanitize=fuzzer-no-link,address,undefined
      -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only)
  set(VISATEC_SANITIZER_LINK_FLAGS -fsanitize=address,undefined)
  add_compile_options(${VISATEC_SANITIZER_COMPILE_FLAGS})
  add_link_options(${VISATEC_SANITIZER_LINK_FLAGS})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(VisatecDependencies)
include(VisatecHelpers)
include(VisatecPlugin)

add_subdirectory(engine)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(nodes)
add_subdirectory(python)
add_subdirectory(tools)

if(VISATEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(VisatecInstall)
