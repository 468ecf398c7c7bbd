#pragma once
// Line plots as PNG or SVG through gnuplot (Debian package gnuplot-nox), for
// the figures people would rather look at than read: servo error curves,
// repeatability against rotation, and so on.
#include <filesystem>
#include <string>
#include <vector>

namespace visatec::plot {

struct Series {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
};

struct LinePlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;
  int width = 800;
  int height = 500;
};

// Writes `file` (.png or .svg, by extension). Throws std::runtime_error when
// gnuplot is missing or fails, naming the cause; the data are left beside the
// plot as FILE.dat either way, so nothing measured is lost.
void write_line_plot(const std::filesystem::path& file, const std::vector<Series>& series,
                     const LinePlotOptions& options);

// Runs gnuplot on a script of one's own, in `working_directory` (empty: this
// process's). Throws std::runtime_error naming the script and gnuplot's message.
void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& working_directory = {});

// True when `gnuplot` can be run here.
bool gnuplot_available();

}  // namespace visatec::plot
