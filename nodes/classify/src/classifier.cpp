#include "visatec/classify/classifier.hpp"

#include <limits>
#include <stdexcept>

#include "visatec/classify/random.hpp"

namespace visatec::classify {

const char* to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::Slhp: return "slhp";
    case ModelKind::Mlhp: return "mlhp";
    case ModelKind::Slp: return "slp";
    case ModelKind::Mlp: return "mlp";
    case ModelKind::Rbf: return "rbf";
  }
  return "?";
}

bool single_layer(ModelKind kind) { return kind == ModelKind::Slhp || kind == ModelKind::Slp; }

Eigen::MatrixXd Classifier::outputs(const Eigen::MatrixXd& x) const {
  if (x.cols() != inputs())
    throw std::invalid_argument("classifier: " + std::to_string(x.cols()) + " features, the model takes " +
                                std::to_string(inputs()));
  const Eigen::MatrixXd scaled = scaling.apply(x);
  return model == ModelKind::Rbf ? rbf.forward(scaled) : network.forward(scaled);
}

OutputCode::Decision Classifier::predict(const Eigen::VectorXd& x) const {
  return code.decide(outputs(x.transpose()).row(0).transpose());
}

std::vector<OutputCode::Decision> Classifier::predict(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd y = outputs(x);
  std::vector<OutputCode::Decision> d(std::size_t(y.rows()));
  for (Eigen::Index i = 0; i < y.rows(); ++i) d[std::size_t(i)] = code.decide(y.row(i).transpose());
  return d;
}

int Classifier::errors(const Dataset& data) const {
  const Eigen::MatrixXd y = outputs(data.features);
  int wrong = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) wrong += !code.correct(y.row(i).transpose(), data.labels(i));
  return wrong;
}

Eigen::Index Classifier::hidden_units() const {
  if (model == ModelKind::Rbf) return rbf.units();
  return network.layers.size() > 1 ? network.layers.front().neurons() : 0;
}

namespace {

int count_errors(const OutputCode& code, const Eigen::MatrixXd& y, const Eigen::VectorXi& labels) {
  int wrong = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) wrong += !code.correct(y.row(i).transpose(), labels(i));
  return wrong;
}

}  // namespace

Classifier train_classifier(const Dataset& data, const ClassifierOptions& options, ClassifierTraining* report) {
  if (data.size() == 0) throw DataError("no training samples");
  if (data.classes() < 2) throw DataError("the training data has " + std::to_string(data.classes()) + " class");
  Classifier c;
  c.model = options.network;
  c.feature_names = data.feature_names;
  c.class_names = data.class_names;
  c.code = OutputCode(options.code, data.classes());
  c.scaling = Standardization::fit(data.features, options.scaling);
  const Eigen::MatrixXd x = c.scaling.apply(data.features);
  const Eigen::MatrixXd t = c.code.targets(data.labels);
  ClassifierTraining best;
  best.training_errors = std::numeric_limits<int>::max();
  best.loss = std::numeric_limits<double>::infinity();
  Random seeds(options.seed);
  if (options.network == ModelKind::Rbf) {
    if (options.hidden > data.size())
      throw DataError(std::to_string(options.hidden) + " RBF centres for " + std::to_string(data.size()) + " samples");
    // Restarts are k-means starts.
    for (int r = 0; r < options.restarts; ++r) {
      RbfNetwork rbf = train_rbf(x, t, options.hidden, options, seeds.split());
      const Eigen::MatrixXd y = rbf.forward(x);
      const int wrong = count_errors(c.code, y, data.labels);
      const double loss = 0.5 * (y - t).squaredNorm();
      if (wrong < best.training_errors || (wrong == best.training_errors && loss < best.loss)) {
        best = {loss, 0, r, wrong};
        c.rbf = std::move(rbf);
      }
      if (options.stop_when_correct && best.training_errors == 0) break;
    }
    if (report) *report = best;
    return c;
  }
  const bool hyper = options.network == ModelKind::Slhp || options.network == ModelKind::Mlhp;
  const NeuronKind hidden_kind = hyper ? NeuronKind::Hypersphere : NeuronKind::Perceptron;
  const NeuronKind output_kind = options.network == ModelKind::Slhp   ? NeuronKind::Hypersphere
                                 : options.network == ModelKind::Mlhp ? options.mlhp_output
                                                                    : NeuronKind::Perceptron;
  std::vector<Eigen::Index> hidden;
  if (!single_layer(options.network)) hidden.push_back(options.hidden);
  auto all_correct = [&](const Network& net) { return count_errors(c.code, net.forward(x), data.labels) == 0; };
  std::function<bool(const Network&)> stop;
  if (options.stop_when_correct) stop = all_correct;
  for (int r = 0; r < options.restarts; ++r) {
    Random random(seeds.split());
    Network net = initial_network(x, hidden, c.code.outputs(), hidden_kind, output_kind, options.slope, random);
    const TrainingResult result = train_network(net, x, t, options, stop);
    const int wrong = count_errors(c.code, net.forward(x), data.labels);
    if (wrong < best.training_errors || (wrong == best.training_errors && result.loss < best.loss)) {
      best = {result.loss, result.iterations, r, wrong};
      c.network = std::move(net);
    }
    if (options.stop_when_correct && best.training_errors == 0) break;
  }
  if (report) *report = best;
  return c;
}

}  // namespace visatec::classify
