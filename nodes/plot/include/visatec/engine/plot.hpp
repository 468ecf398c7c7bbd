#pragma once
// MIGRATION ONLY: nodes/servo/src/servo_nodes.cpp includes this path and the
// unqualified names; it goes when the servo nodes include visatec/plot/plot.hpp.
#include "visatec/plot/plot.hpp"

namespace visatec {
using PlotSeries = plot::Series;
using PlotOptions = plot::LinePlotOptions;
using plot::write_line_plot;
}  // namespace visatec
