// Training: deterministic from the seed, a disc that one hypersphere neuron
// separates and one perceptron cannot (seed fig. 3.1), k-means and RBF.
#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/classify/classifier.hpp"
#include "visatec/classify/kmeans.hpp"
#include "visatec/classify/random.hpp"

using namespace visatec::classify;

namespace {

// Points inside a disc of radius 1 around (2, -1) against a ring around it.
Dataset disc_and_ring(std::uint64_t seed, int count) {
  Random random(seed);
  Dataset d;
  d.feature_names = {"x", "y"};
  d.class_names = {"inside", "outside"};
  d.features.resize(2 * count, 2);
  d.labels.resize(2 * count);
  for (int i = 0; i < 2 * count; ++i) {
    const bool inside = i < count;
    const double r = inside ? random.uniform(0.0, 0.8) : random.uniform(1.3, 2.0);
    const double a = random.uniform(0.0, 6.283185307179586);
    d.features.row(i) << 2.0 + r * std::cos(a), -1.0 + r * std::sin(a);
    d.labels(i) = inside ? 0 : 1;
  }
  return d;
}

ClassifierOptions options_for(ModelKind model) {
  ClassifierOptions o;
  o.network = model;
  o.hidden = 3;
  o.iterations = 60;
  o.restarts = 2;
  o.seed = 11;
  return o;
}

}  // namespace

TEST_CASE("classify: training is deterministic from the seed", "[classify][training]") {
  const Dataset data = disc_and_ring(3, 30);
  for (const ModelKind model : {ModelKind::Slhp, ModelKind::Mlhp, ModelKind::Slp, ModelKind::Mlp, ModelKind::Rbf})
    for (const Optimizer optimizer : {Optimizer::LevenbergMarquardt, Optimizer::Rprop}) {
      CAPTURE(to_string(model), int(optimizer));
      ClassifierOptions o = options_for(model);
      o.optimizer = optimizer;
      const Classifier a = train_classifier(data, o);
      const Classifier b = train_classifier(data, o);
      const Eigen::MatrixXd ya = a.outputs(data.features), yb = b.outputs(data.features);
      CHECK(ya == yb);  // bit for bit
      o.seed = 12;
      const Classifier c = train_classifier(data, o);
      CHECK(c.outputs(data.features) != ya);
    }
}

TEST_CASE("classify: one hypersphere neuron separates a disc that a perceptron cannot", "[classify][training]") {
  const Dataset data = disc_and_ring(5, 40);
  ClassifierOptions o;
  o.code = CodeKind::Binary;  // two classes: one output neuron
  o.iterations = 100;
  o.restarts = 3;
  o.network = ModelKind::Slhp;
  ClassifierTraining report;
  const Classifier sphere = train_classifier(data, o, &report);
  REQUIRE(sphere.network.layers.size() == 1);
  REQUIRE(sphere.network.layers[0].neurons() == 1);
  CHECK(report.training_errors == 0);
  CHECK(sphere.errors(disc_and_ring(6, 100)) <= 2);
  o.network = ModelKind::Slp;
  const Classifier plane = train_classifier(data, o, &report);
  CHECK(report.training_errors >= 20);
}

TEST_CASE("classify: Rprop with cross-entropy trains too", "[classify][training]") {
  const Dataset data = disc_and_ring(8, 30);
  ClassifierOptions o;
  o.network = ModelKind::Mlhp;
  o.hidden = 2;
  o.optimizer = Optimizer::Rprop;
  o.loss = Loss::CrossEntropy;
  o.iterations = 400;
  ClassifierTraining report;
  train_classifier(data, o, &report);
  CHECK(report.training_errors == 0);
}

TEST_CASE("classify: stop_when_correct ends training once the training data is right", "[classify][training]") {
  const Dataset data = disc_and_ring(9, 30);
  ClassifierOptions o;
  o.network = ModelKind::Slhp;
  o.iterations = 500;
  o.tolerance = 0.0;
  ClassifierTraining full, early;
  train_classifier(data, o, &full);
  o.stop_when_correct = true;
  train_classifier(data, o, &early);
  CHECK(early.training_errors == 0);
  CHECK(early.iterations < full.iterations);
}

TEST_CASE("classify: k-means finds separated clusters, an RBF network with a centre per sample interpolates",
          "[classify][rbf]") {
  Random random(2);
  Eigen::MatrixXd x(60, 2);
  const Eigen::Vector2d centres[] = {{0, 0}, {5, 5}, {-5, 4}};
  for (int i = 0; i < 60; ++i) x.row(i) = centres[i % 3].transpose() + 0.3 * Eigen::RowVector2d(random.normal(), random.normal());
  const KMeansResult k = kmeans(x, 3, 4);
  for (const auto& c : centres) {
    double nearest = 1e9;
    for (int j = 0; j < 3; ++j) nearest = std::min(nearest, (k.centres.row(j).transpose() - c).norm());
    CHECK(nearest < 0.3);
  }
  CHECK(kmeans(x, 3, 4).centres == k.centres);

  Dataset d = disc_and_ring(4, 15);
  ClassifierOptions o;
  o.network = ModelKind::Rbf;
  o.hidden = int(d.size());
  o.width_scale = 0.5;
  o.ridge = 1e-12;
  ClassifierTraining report;
  const Classifier rbf = train_classifier(d, o, &report);
  CHECK(report.training_errors == 0);
  const Eigen::MatrixXd y = rbf.outputs(d.features);
  CHECK((y - rbf.code.targets(d.labels)).cwiseAbs().maxCoeff() < 1e-3);
  o.hidden = int(d.size()) + 1;
  CHECK_THROWS_AS(train_classifier(d, o), DataError);
}
