// Seed 3.1.4, table 3.1: SLHP, SLP and RBF on Fisher's Iris data, 39 random
// training vectors and 111 for testing, in configurations C1 (three output
// neurons, one-hot) and C2 (two output neurons, binary code).
#include <cmath>
#include <numeric>
#include <sstream>

#include <tbb/parallel_for.h>

#include "experiments.hpp"
#include "visatec/classify/random.hpp"

namespace visatec::classify::experiments {

namespace {

struct Network {
  std::string name;
  ModelKind kind;
  int rbf_units;  // 0: as many as output neurons (the seed's comparison)
  int seed_train[2], seed_test[2];  // table 3.1, C1 and C2; -1: not in the table
};

struct Errors {
  int train = 0, test = 0;
};

// The seed's split: `count` of the samples at random for training.
std::pair<Dataset, Dataset> random_split(const Dataset& data, std::size_t count, std::uint64_t seed) {
  std::vector<Eigen::Index> order(std::size_t(data.size()));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  Random random(seed);
  random.shuffle(order);
  return {data.subset({order.begin(), order.begin() + std::ptrdiff_t(count)}),
          data.subset({order.begin() + std::ptrdiff_t(count), order.end()})};
}

// Rprop on the cross-entropy with a little weight decay; the features share a
// unit (cm), so they are centred but keep their metric.
ClassifierOptions iris_options(const Network& n, CodeKind code, ScalingKind scaling, std::uint64_t seed) {
  ClassifierOptions o;
  o.network = n.kind;
  o.code = code;
  o.optimizer = Optimizer::Rprop;
  o.loss = Loss::CrossEntropy;
  o.iterations = 500;
  o.restarts = 5;
  o.weight_decay = 0.01;
  o.scaling = scaling;
  o.seed = seed;
  o.hidden = n.rbf_units > 0 ? n.rbf_units : (code == CodeKind::OneHot ? 3 : 2);
  return o;
}

struct Summary {
  double mean = 0, spread = 0;
};
Summary summarise(const std::vector<int>& v) {
  Summary s;
  for (int x : v) s.mean += x;
  s.mean /= double(v.size());
  for (int x : v) s.spread += (x - s.mean) * (x - s.mean);
  s.spread = std::sqrt(s.spread / double(v.size() > 1 ? v.size() - 1 : 1));
  return s;
}

}  // namespace

std::string run_iris(const Settings& settings, Progress& progress) {
  const Dataset data = read_csv(settings.iris_csv);
  const std::vector<Network> networks = {
      {"SLHP", ModelKind::Slhp, 0, {0, 0}, {7, 7}},
      {"SLP", ModelKind::Slp, 0, {0, 9}, {2, 31}},
      {"RBF", ModelKind::Rbf, 0, {2, 10}, {11, 20}},
      {"RBF, 10 centres", ModelKind::Rbf, 10, {-1, -1}, {-1, -1}},
  };
  const CodeKind codes[] = {CodeKind::OneHot, CodeKind::Binary};
  // results[network][code][split]; split 0 is the fixed one.
  const int splits = settings.splits;
  std::vector<std::vector<std::vector<Errors>>> results(
      networks.size(), std::vector<std::vector<Errors>>(2, std::vector<Errors>(std::size_t(splits + 1))));
  progress("iris: " + std::to_string(data.size()) + " samples, the fixed split and " + std::to_string(splits) +
           " random splits of 39 training and 111 test vectors");
  tbb::parallel_for(0, splits + 1, [&](int s) {
    const std::uint64_t split_seed = s == 0 ? settings.fixed_split : settings.seed * 1000 + std::uint64_t(s);
    const auto [train, test] = random_split(data, 39, split_seed);
    for (std::size_t n = 0; n < networks.size(); ++n)
      for (int c = 0; c < 2; ++c) {
        ClassifierTraining report;
        const Classifier classifier =
            train_classifier(train, iris_options(networks[n], codes[c], settings.iris_scaling, settings.seed + std::uint64_t(s)),
                             &report);
        results[n][std::size_t(c)][std::size_t(s)] = {report.training_errors, classifier.errors(test)};
      }
    progress(s == 0 ? "iris: fixed split done" : "iris: split " + std::to_string(s) + " done");
  });

  std::ostringstream md;
  md << "### Iris (seed 3.1.4, table 3.1)\n\n"
     << "Misclassified vectors of 39 training and 111 test vectors. Fixed split: `--iris-split "
     << settings.fixed_split << "`; mean and standard deviation over " << splits
     << " random splits. C1: three output neurons, one-hot; C2: two output neurons, (1, 0), (0, 1), (1, 1). "
     << "SLHP and SLP: iRprop+ on the cross-entropy, 500 iterations, weight decay 0.01, best of 5 initialisations "
     << "by training error; RBF: k-means centres (best of 5 starts), as many as output neurons unless stated, "
        "least-squares output. Features "
     << (settings.iris_scaling == ScalingKind::Centre        ? "centred, not rescaled (one unit, cm)"
         : settings.iris_scaling == ScalingKind::Standardize ? "standardised"
                                                             : "as they are")
     << ".\n\n"
     << "| network | config | train (fixed) | test (fixed) | train, mean ± sd | test, mean ± sd | seed train | seed test |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c)
    for (std::size_t n = 0; n < networks.size(); ++n) {
      const auto& r = results[n][std::size_t(c)];
      std::vector<int> train, test;
      for (int s = 1; s <= splits; ++s) {
        train.push_back(r[std::size_t(s)].train);
        test.push_back(r[std::size_t(s)].test);
      }
      const Summary a = summarise(train), b = summarise(test);
      auto seed_value = [](int v) { return v < 0 ? std::string("") : std::to_string(v); };
      md << "| " << networks[n].name << " | C" << (c + 1) << " | " << r[0].train << " | " << r[0].test << " | "
         << format_fixed(a.mean, 2) << " ± " << format_fixed(a.spread, 2) << " | " << format_fixed(b.mean, 2) << " ± "
         << format_fixed(b.spread, 2) << " | " << seed_value(networks[n].seed_train[c]) << " | "
         << seed_value(networks[n].seed_test[c]) << " |\n";
    }
  md << "\n";
  return md.str();
}

}  // namespace visatec::classify::experiments
