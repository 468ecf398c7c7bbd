#include "repeatability_report.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace visatec::tools {

namespace fs = std::filesystem;

namespace {
std::ofstream open_for_writing(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("visatec-repeatability: cannot write " + file.string());
  return out;
}

std::string epsilon_tag(double epsilon) {
  std::ostringstream s;
  s << epsilon;
  std::string tag = s.str();
  for (char& c : tag)
    if (c == '.') c = 'p';
  return tag;
}

const char* axis_label(const std::string& transformation) {
  if (transformation == "scale") return "scale factor";
  if (transformation == "rotation") return "rotation (degrees)";
  return "view angle (degrees)";
}
}  // namespace

void write_repeatability_csv(const fs::path& file, const std::vector<features::RepeatabilityRow>& rows) {
  auto out = open_for_writing(file);
  out << "image,transformation,parameter,detector,epsilon,reference_points,transformed_points,repeated,"
         "repeatability_percent\n";
  for (const auto& r : rows)
    out << r.image << ',' << r.transformation << ',' << r.parameter << ",\"" << r.detector << "\"," << r.epsilon << ','
        << r.count.reference << ',' << r.count.transformed << ',' << r.count.repeated << ',' << std::fixed
        << std::setprecision(2) << 100.0 * r.count.rate() << std::defaultfloat << '\n';
}

std::vector<fs::path> write_repeatability_plots(const fs::path& directory,
                                                const std::vector<features::RepeatabilityRow>& rows,
                                                const std::vector<std::string>& detectors,
                                                const std::vector<double>& epsilons) {
  const std::vector<std::string> transformations{"scale", "rotation", "view"};
  std::set<std::string> images;
  for (const auto& r : rows)
    if (r.transformation != "pair") images.insert(r.image);
  std::vector<fs::path> scripts;
  for (const auto& image : images) {
    // (transformation, epsilon) -> parameter -> detector -> percent
    std::map<std::pair<std::string, double>, std::map<double, std::map<std::string, double>>> table;
    for (const auto& r : rows)
      if (r.image == image) table[{r.transformation, r.epsilon}][r.parameter][r.detector] = 100.0 * r.count.rate();
    const fs::path script = directory / (image + ".gp");
    auto gp = open_for_writing(script);
    gp << "# gnuplot " << script.filename().string() << " (run in this folder) -> " << image << "_repeatability.png\n"
       << "set terminal pngcairo size 1100,1200 font 'sans,10'\n"
       << "set output '" << image << "_repeatability.png'\n"
       << "set multiplot layout " << transformations.size() << "," << epsilons.size() << " title 'Repeatability: "
       << image << "'\n"
       << "set yrange [0:105]\nset ylabel 'repeatability (%)'\nset grid\nset key bottom left\n";
    for (const auto& t : transformations)
      for (double e : epsilons) {
        const std::string data = image + "_" + t + "_eps" + epsilon_tag(e) + ".dat";
        auto out = open_for_writing(directory / data);
        out << "# " << axis_label(t);
        for (const auto& d : detectors) out << " | " << d;
        out << '\n';
        for (const auto& [parameter, by_detector] : table[{t, e}]) {
          out << parameter;
          for (const auto& d : detectors) {
            const auto it = by_detector.find(d);
            out << ' ' << (it == by_detector.end() ? std::string("NaN") : std::to_string(it->second));
          }
          out << '\n';
        }
        gp << "set title '" << t << ", epsilon = " << e << " px'\nset xlabel '" << axis_label(t) << "'\n"
           << (t == "scale" ? "set logscale x 2\nset xtics (0.5, 0.75, 1, 1.5, 2)\n" : "unset logscale x\nset xtics auto\n")
           << "plot ";
        for (std::size_t i = 0; i < detectors.size(); ++i)
          gp << (i ? ", \\\n     " : "") << "'" << data << "' using 1:" << i + 2 << " with linespoints title '"
             << detectors[i] << "'";
        gp << '\n';
      }
    gp << "unset multiplot\n";
    scripts.push_back(script);
  }
  return scripts;
}

std::string repeatability_summary(const std::vector<features::RepeatabilityRow>& rows) {
  // (image, transformation, epsilon, detector) -> (sum, count), in first-seen detector order.
  std::map<std::tuple<std::string, std::string, double>, std::vector<std::pair<std::string, std::pair<double, int>>>>
      table;
  for (const auto& r : rows) {
    auto& entries = table[{r.image, r.transformation, r.epsilon}];
    auto it = std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.first == r.detector; });
    if (it == entries.end()) {
      entries.push_back({r.detector, {0.0, 0}});
      it = entries.end() - 1;
    }
    it->second.first += 100.0 * r.count.rate();
    it->second.second += 1;
  }
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "mean repeatability (%) over each sweep\n";
  for (const auto& [key, entries] : table) {
    const auto& [image, transformation, epsilon] = key;
    s << "  " << std::setw(14) << std::left << image << std::setw(9) << transformation << " eps " << std::setw(4)
      << epsilon << ":";
    for (const auto& [detector, sum] : entries) s << "  " << detector << " " << sum.first / sum.second;
    s << '\n';
  }
  return s.str();
}

}  // namespace visatec::tools
