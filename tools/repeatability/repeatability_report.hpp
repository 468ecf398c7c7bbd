#pragma once
// Output of the repeatability tool: the CSV, per-plot data files, a gnuplot
// script and (when gnuplot is installed) the PNG figures.
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/features/repeatability.hpp"

namespace visatec::tools {

// One CSV row per RepeatabilityRow: image, transformation, parameter, detector,
// epsilon, reference_points, transformed_points, repeated, repeatability_percent.
void write_repeatability_csv(const std::filesystem::path& file, const std::vector<features::RepeatabilityRow>& rows);

// Writes <image>_<transformation>_eps<e>.dat files and <image>.gp, one 3 x 2
// multiplot per image (rows scale, rotation, view; columns the two epsilons),
// like the seed's figs. 2.37/2.38. Returns the script paths.
std::vector<std::filesystem::path> write_repeatability_plots(const std::filesystem::path& directory,
                                                             const std::vector<features::RepeatabilityRow>& rows,
                                                             const std::vector<std::string>& detectors,
                                                             const std::vector<double>& epsilons);

// Mean repeatability (percent) per image, transformation, detector and epsilon, as a text table.
std::string repeatability_summary(const std::vector<features::RepeatabilityRow>& rows);

}  // namespace visatec::tools
