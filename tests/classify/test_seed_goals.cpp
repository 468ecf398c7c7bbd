// Two of the seed's experiments (3.1.4) as regressions, with the options of
// visatec-classify-experiments: Iris C2 on its fixed split, and an MLHP with
// 6 hidden neurons on the two spirals.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "visatec/classify/classifier.hpp"
#include "visatec/classify/random.hpp"
#include "visatec/classify/two_spirals.hpp"

using namespace visatec::classify;

TEST_CASE("classify: Iris C2: the SLHP misclassifies at most 7 of 111 test vectors on the fixed split", "[classify][seed]") {
  const Dataset data = read_csv(VISATEC_SOURCE_DIR "/nodes/classify/data/iris.csv");
  std::vector<Eigen::Index> order(150);
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  Random random(1);  // --iris-split 1
  random.shuffle(order);
  const Dataset train = data.subset({order.begin(), order.begin() + 39});
  const Dataset test = data.subset({order.begin() + 39, order.end()});
  ClassifierOptions o;
  o.network = ModelKind::Slhp;
  o.code = CodeKind::Binary;
  o.optimizer = Optimizer::Rprop;
  o.loss = Loss::CrossEntropy;
  o.iterations = 500;
  o.restarts = 5;
  o.weight_decay = 0.01;
  o.scaling = ScalingKind::Centre;
  o.seed = 1;  // --seed 1, split 0
  ClassifierTraining report;
  const Classifier slhp = train_classifier(train, o, &report);
  REQUIRE(slhp.network.layers.size() == 1);
  CHECK(slhp.network.layers[0].neurons() == 2);
  CHECK(report.training_errors == 0);
  CHECK(slhp.errors(test) <= 7);
  // Two hyperplanes cannot do it (table 3.1: SLP 9 training errors).
  o.network = ModelKind::Slp;
  train_classifier(train, o, &report);
  CHECK(report.training_errors >= 3);
}

TEST_CASE("classify: two spirals: an MLHP with 6 hidden neurons classifies all 194 points", "[classify][seed]") {
  const Dataset d = two_spirals();
  ClassifierOptions o;
  o.network = ModelKind::Mlhp;
  o.hidden = 6;
  o.mlhp_output = NeuronKind::Hypersphere;
  o.iterations = 2000;
  o.restarts = 23;  // the tool's search (up to 100 initialisations) stops at the 23rd
  o.stop_when_correct = true;
  o.scaling = ScalingKind::Standardize;
  o.seed = 1;
  ClassifierTraining report;
  const Classifier mlhp = train_classifier(d, o, &report);
  CHECK(report.training_errors == 0);
  CHECK(report.restart == 22);
  CHECK(mlhp.errors(d) == 0);
}
