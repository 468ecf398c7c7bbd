// visatec-classify-experiments: the seed's hypersphere-neuron experiments
// (report 3.1.4) in one run: Iris (table 3.1), the two spirals (fig. 3.3) and
// object classes from PCA (figs. 3.4-3.6). Writes results.md and PNG figures
// to the output folder; the rendered views are cached there.
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <CLI/CLI.hpp>

#include "experiments.hpp"

using namespace visatec::classify::experiments;

int main(int argc, char** argv) {
  CLI::App app{"The seed's hypersphere-neuron experiments (VISATEC report 3.1.4): Iris, two spirals, PCA objects"};
  Settings s;
  s.output = "classify-experiments";
  s.iris_csv = std::filesystem::path(VISATEC_SOURCE_DIR) / "nodes/classify/data/iris.csv";
  s.scenes = std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes";
  std::vector<std::string> which = {"iris", "spirals", "objects"};
  app.add_option("-o,--output", s.output, "output folder: results.md, PNG figures, views/ (the render cache)");
  app.add_option("--experiments", which, "which of iris, spirals, objects")->delimiter(',')
      ->check(CLI::IsMember({"iris", "spirals", "objects"}));
  app.add_option("--iris", s.iris_csv, "the Iris CSV")->check(CLI::ExistingFile);
  app.add_option("--scenes", s.scenes, "the sim's scene folder (workplace.pov)")->check(CLI::ExistingDirectory);
  app.add_option("--povray", s.povray, "the povray program");
  app.add_option("--seed", s.seed, "of the initial weights, the k-means starts and the random Iris splits");
  app.add_option("--iris-splits", s.splits, "random Iris splits")->check(CLI::Range(1, 1000));
  app.add_option("--iris-split", s.fixed_split, "the seed of the fixed Iris split");
  app.add_option("--iris-scaling", s.iris_scaling,
                 "Iris features: none, centre (default: the four share a unit, cm) or standardize")
      ->transform(CLI::CheckedTransformer(std::map<std::string, visatec::classify::ScalingKind>{
          {"none", visatec::classify::ScalingKind::None},
          {"centre", visatec::classify::ScalingKind::Centre},
          {"standardize", visatec::classify::ScalingKind::Standardize}}));
  app.add_option("--restarts", s.restarts, "spirals and objects: initialisations per hidden size")
      ->check(CLI::Range(1, 100000));
  app.add_option("--iterations", s.iterations, "spirals and objects: Levenberg-Marquardt iterations")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-hidden", s.max_hidden, "spirals and objects: the largest RBF size tried")
      ->check(CLI::Range(1, 10000));
  app.add_option("--max-hidden-trained", s.max_hidden_trained,
                 "spirals and objects: the largest MLHP and MLP size tried")
      ->check(CLI::Range(1, 10000));
  app.add_option("--render-size", s.render_size, "objects: rendered view size, pixels")->check(CLI::Range(48, 1024));
  app.add_option("--pca-objects", s.pca_objects,
                 "objects: project onto the principal components of each of 0 the power socket, 1 the motor "
                 "housing, 2 the milk carton")
      ->delimiter(',')
      ->check(CLI::Range(0, 2));
  app.add_flag("!--no-seed-sizes", s.seed_sizes, "spirals: skip the maps at the seed's sizes");
  CLI11_PARSE(app, argc, argv);

  const std::set<std::string> run(which.begin(), which.end());
  try {
    std::filesystem::create_directories(s.output);
    Progress progress;
    std::string md = "## Hypersphere neurons: the seed's experiments (3.1.4)\n\n";
    md += "`visatec-classify-experiments";
    for (int i = 1; i < argc; ++i) md += std::string(" ") + argv[i];
    md += "`\n\n";
    if (run.count("iris")) md += run_iris(s, progress);
    if (run.count("spirals")) md += run_spirals(s, progress);
    if (run.count("objects")) md += run_objects(s, progress);
    const auto file = s.output / "results.md";
    std::ofstream(file) << md;
    std::cout << md;
    progress("wrote " + file.string());
  } catch (const std::exception& e) {
    std::cerr << "visatec-classify-experiments: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
