// visatec_plot: gnuplot line plots whose titles cannot run commands, data at
// full precision, and errors that name the script.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/scratch_files.hpp"
#include "visatec/plot/plot.hpp"

namespace fs = std::filesystem;
using namespace visatec;

namespace {
std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path scratch(const std::string& name) { return visatec::test::scratch_folder("plot/" + name); }
}  // namespace

TEST_CASE("plot titles cannot run commands, and the data keep full precision", "[plot]") {
  const auto dir = scratch("titles");
  const auto marker = dir / "ran";
  plot::LinePlotOptions options;
  options.title = "it's `touch " + marker.string() + "`";
  options.x_label = "x \"quoted\" \\ back\nslash";
  std::vector<plot::Series> series{{"series `touch " + marker.string() + "`", {1234567.891, 1234567.892}, {0.1, 0.2}}};
  if (plot::gnuplot_available()) {
    plot::write_line_plot(dir / "plot.svg", series, options);
    CHECK(fs::exists(dir / "plot.svg"));
    CHECK_FALSE(fs::exists(dir / "plot.svg.gp"));  // the script goes once the plot is drawn
  } else {
    CHECK_THROWS_WITH(plot::write_line_plot(dir / "plot.svg", series, options),
                      Catch::Contains("gnuplot") && Catch::Contains("plot.svg.dat"));
  }
  CHECK_FALSE(fs::exists(marker));  // gnuplot expands `...` inside double quotes
  const std::string data = slurp(dir / "plot.svg.dat");
  CHECK(data.find("1234567.891") != std::string::npos);
  CHECK(data.find("1234567.892") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("run_gnuplot runs a script in its folder and reports gnuplot's message", "[plot]") {
  if (!plot::gnuplot_available()) {
    WARN("gnuplot is not installed");
    return;
  }
  const auto dir = scratch("script");
  std::ofstream(dir / "ok.gp") << "set terminal svg\nset output 'relative.svg'\nplot x\n";
  plot::run_gnuplot("ok.gp", dir);
  CHECK(fs::exists(dir / "relative.svg"));
  std::ofstream(dir / "bad.gp") << "plot no_such_function_here(x)\n";
  CHECK_THROWS_WITH(plot::run_gnuplot(dir / "bad.gp"),
                    Catch::Contains("gnuplot failed on " + (dir / "bad.gp").string()) &&
                        Catch::Contains("exited with status") && Catch::Contains("no_such_function_here"));
  fs::remove_all(dir);
}
