visatec_test(visatec_plot_tests SOURCES test_plot.cpp LIBS visatec_plot)
