#include "visatec/plot/plot.hpp"

#include <chrono>
#include <fstream>
#include <stdexcept>

#include "visatec/engine/process.hpp"

namespace visatec::plot {

namespace {
// A gnuplot single-quoted string: no backslash escapes and, unlike double
// quotes, no `command` substitution (a title with backquotes would run a shell).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "'";
}

// A plot takes well under a second; a gnuplot that hangs must not hang its caller.
constexpr std::chrono::seconds kGnuplotTimeout{60};
}  // namespace

void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& working_directory) {
  ProcessOptions gnuplot;
  gnuplot.argv = {"gnuplot", script.string()};
  gnuplot.working_directory = working_directory;
  gnuplot.timeout = kGnuplotTimeout;
  try {
    run_process(gnuplot);
  } catch (const ProcessError& e) {
    throw std::runtime_error("gnuplot failed on " + script.string() + " (Debian package gnuplot-nox): " + e.what());
  }
}

bool gnuplot_available() {
  ProcessOptions version;
  version.argv = {"gnuplot", "--version"};
  version.timeout = kGnuplotTimeout;
  try {
    run_process(version);
    return true;
  } catch (const ProcessError&) {
    return false;
  }
}

void write_line_plot(const std::filesystem::path& file, const std::vector<Series>& series,
                     const LinePlotOptions& options) {
  const std::string data_file = file.string() + ".dat";
  {
    std::ofstream data(data_file);
    if (!data) throw std::runtime_error(data_file + ": cannot write plot data");
    data.precision(17);  // the default 6 digits would lose measured values (1234567.8 -> 1.23457e+06)
    for (const auto& s : series) {
      data << "# " << s.title << "\n";
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) data << s.x[i] << " " << s.y[i] << "\n";
      data << "\n\n";  // gnuplot's index separator
    }
  }
  const bool svg = file.extension() == ".svg";
  const std::string script_file = file.string() + ".gp";
  {
    std::ofstream gp(script_file);
    gp << "set terminal " << (svg ? "svg" : "pngcairo") << " size " << options.width << "," << options.height
       << " enhanced font 'sans,11'\n";
    gp << "set output " << quoted(file.string()) << "\n";
    gp << "set title " << quoted(options.title) << " noenhanced\n";
    gp << "set xlabel " << quoted(options.x_label) << " noenhanced\n";
    gp << "set ylabel " << quoted(options.y_label) << " noenhanced\n";
    gp << "set grid\nset key outside right top noenhanced\n";
    if (options.log_y) gp << "set logscale y\n";
    gp << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i)
      gp << (i ? ", " : "") << quoted(data_file) << " index " << i << " using 1:2 with linespoints title "
         << quoted(series[i].title);
    gp << "\n";
    if (!gp) throw std::runtime_error(script_file + ": cannot write the gnuplot script");
  }
  try {
    run_gnuplot(script_file);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot draw " + file.string() + ": " + e.what() + "; the data are in " + data_file);
  }
  std::filesystem::remove(script_file);
}

}  // namespace visatec::plot
