# visatec_support: running programs (visatec/engine/process.hpp) for POV-Ray,
# gnuplot and the tests that run the CLI, and a terminal progress bar
# (visatec/engine/progress_bar.hpp). The C++ library and POSIX only.
visatec_library(visatec_support SOURCES src/process.cpp src/progress_bar.cpp)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
