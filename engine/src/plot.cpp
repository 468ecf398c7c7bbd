#include "visatec/engine/plot.hpp"

#include <spawn.h>
#include <fcntl.h>
#include <cerrno>
#include <sys/wait.h>

#include <fstream>
#include <stdexcept>

extern char** environ;

namespace visatec {

namespace {
// A gnuplot single-quoted string: no backslash escapes and, unlike double
// quotes, no `command` substitution (a title with backquotes ran a shell).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "'";
}
}  // namespace

void write_line_plot(const std::filesystem::path& file, const std::vector<PlotSeries>& series,
                     const PlotOptions& options) {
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
  // gnuplot by argv, never through a shell.
  pid_t pid = 0;
  std::string program = "gnuplot";
  char* argv[] = {program.data(), const_cast<char*>(script_file.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error("cannot run gnuplot to draw " + file.string() +
                             " (install the Debian package gnuplot-nox); the data are in " + data_file);
  int status = 0;
  // A signal (Ctrl-C, with the CLI's handler) interrupts waitpid: wait again,
  // or a still-running gnuplot would count as a success.
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("lost track of gnuplot drawing " + file.string());
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed to draw " + file.string() + " (script " + script_file + ")");
  std::filesystem::remove(script_file);
}

}  // namespace visatec
