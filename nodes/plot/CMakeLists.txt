# visatec_plot: PNG/SVG line plots through gnuplot, for the servo nodes and
# tools/repeatability. Beside the nodes, not in tools, because nodes use it;
# no engine: it runs gnuplot through visatec_support.
visatec_library(visatec_plot SOURCES src/plot.cpp PRIVATE_DEPS visatec_support)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
