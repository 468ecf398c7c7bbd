# visatec_support: running programs (visatec/engine/process.hpp) for POV-Ray,
# gnuplot and the tests that run the CLI. The C++ library and POSIX only.
visatec_library(visatec_support SOURCES src/process.cpp)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
