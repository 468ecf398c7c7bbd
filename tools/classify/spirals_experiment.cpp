// Seed fig. 3.3: the two-spirals benchmark (Lang and Witbrock 1988; CMU
// benchmark collection): 2 x 97 points on two spirals of three turns. The
// fewest hidden neurons at 100 % training accuracy for MLHP, MLP and RBF, and
// their decision maps.
#include <cmath>
#include <sstream>

#include <tbb/parallel_invoke.h>

#include "decision_map.hpp"
#include "visatec/classify/two_spirals.hpp"
#include "experiments.hpp"

namespace visatec::classify::experiments {

namespace {

void write_map(const Classifier& c, const Dataset& d, const std::filesystem::path& file) {
  MapFrame f;
  f.u0 = f.v0 = -7.0;
  f.u1 = f.v1 = 7.0;
  cv::Mat map = decision_map(c, f, [](double u, double v) { return Eigen::Vector2d(u, v).eval(); });
  std::vector<cv::Point2d> uv;
  std::vector<int> labels;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    uv.emplace_back(d.features(i, 0), d.features(i, 1));
    labels.push_back(d.labels(i));
  }
  draw_samples(map, f, uv, labels, 2);
  write_png(file, map);
}

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

}  // namespace

std::string run_spirals(const Settings& settings, Progress& progress) {
  const Dataset d = two_spirals();
  const std::vector<int> sizes = hidden_schedule(std::min(settings.max_hidden_trained, int(d.size())));
  const std::vector<int> rbf_sizes = hidden_schedule(std::min(settings.max_hidden, int(d.size())));
  progress("spirals: 194 points; hidden sizes up to " + std::to_string(sizes.back()) + " (RBF " +
           std::to_string(rbf_sizes.back()) + "), " + std::to_string(settings.restarts) + " initialisations each");
  SearchResult mlhp, mlp, rbf;
  tbb::parallel_invoke([&] { mlhp = fewest_hidden("spirals", "MLHP", d, search_options(ModelKind::Mlhp, settings), sizes, progress); },
                       [&] { mlp = fewest_hidden("spirals", "MLP", d, search_options(ModelKind::Mlp, settings), sizes, progress); },
                       [&] { rbf = fewest_hidden("spirals", "RBF", d, search_options(ModelKind::Rbf, settings), rbf_sizes, progress); });
  struct Row {
    const SearchResult* result;
    int seed_hidden;
    const char* seed_accuracy;
  };
  const Row rows[] = {{&mlhp, 10, "100 %"}, {&mlp, 60, "97 %"}, {&rbf, 80, "100 %"}};
  std::ostringstream md;
  md << "### Two spirals (seed fig. 3.3)\n\n"
     << "194 points, three turns. The fewest hidden neurons (RBF: centres) that classify all 194 correctly; sizes "
     << "tried: 1-12, then steps of 2 to 30, of 5 to 100, then of 10, up to " << sizes.back() << " (RBF "
     << rbf_sizes.back() << "); per size up to " << settings.restarts << " initialisations of Levenberg-Marquardt, "
     << settings.iterations
     << " iterations each (RBF: k-means starts); coordinates standardised. MLHP: hypersphere hidden and output "
        "neurons. Maps: white and black the two classes, grey unreliable (confidence below 0.5, i.e. an output more "
        "than 0.25 from its code).\n\n"
     << "| network | fewest hidden, 100 % | map | seed |\n|---|---|---|---|\n";
  for (const Row& r : rows) {
    const std::string file = "spirals_" + lower(r.result->name) + ".png";
    write_map(r.result->classifier, d, settings.output / file);
    const std::string found =
        r.result->fewest > 0
            ? std::to_string(r.result->fewest)
            : "none up to " + std::to_string(r.result->steps.back().hidden) + " (best " +
                  format_fixed(100.0 * (1.0 - r.result->classifier_errors / 194.0), 1) + " % at " +
                  std::to_string(r.result->classifier.hidden_units()) + ")";
    md << "| " << r.result->name << " | " << found << " | [" << file << "](" << file << ") | "
       << r.seed_hidden << " (" << r.seed_accuracy << ") |\n";
  }
  if (settings.seed_sizes) {
    // The seed's sizes, for a map beside each of fig. 3.3's.
    md << "\nAt the seed's sizes:\n\n| network | hidden | training accuracy | map |\n|---|---|---|---|\n";
    for (const Row& r : rows) {
      ClassifierOptions o = search_options(r.result->classifier.model, settings);
      o.hidden = r.seed_hidden;
      ClassifierTraining report;
      const Classifier c = train_classifier(d, o, &report);
      const std::string file = "spirals_" + lower(r.result->name) + "_" + std::to_string(r.seed_hidden) + ".png";
      write_map(c, d, settings.output / file);
      progress("spirals: " + r.result->name + " at the seed's " + std::to_string(r.seed_hidden) + ": " +
               std::to_string(report.training_errors) + " training errors");
      md << "| " << r.result->name << " | " << r.seed_hidden << " | "
         << format_fixed(100.0 * (1.0 - report.training_errors / 194.0), 1) << " % | [" << file << "](" << file
         << ") |\n";
    }
  }
  md << "\n";
  return md.str();
}

}  // namespace visatec::classify::experiments
