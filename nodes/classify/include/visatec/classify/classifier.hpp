#pragma once
// The classifiers of seed chapter 3 behind one interface, so that all compare
// in one run: SLHP and MLHP (hypersphere neurons), SLP and MLP (perceptrons),
// each trained by back-propagation, and an RBF network. Inputs are
// scaled with the training data's statistics, classes coded one-hot or
// binary on the outputs.
//
//   classify::ClassifierOptions options;
//   options.network = classify::ModelKind::Mlhp;
//   options.hidden = 10;
//   classify::Classifier c = classify::train_classifier(read_csv("train.csv"), options);
//   classify::save_model(c, "model.json");
//   auto decision = c.predict(x);  // label, confidence
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visatec/classify/dataset.hpp"
#include "visatec/classify/network.hpp"
#include "visatec/classify/output_code.hpp"
#include "visatec/classify/rbf_network.hpp"
#include "visatec/classify/scaling.hpp"
#include "visatec/classify/training.hpp"

namespace visatec::classify {

enum class ModelKind {
  Slhp,  // single-layer hypersphere perceptron
  Mlhp,  // hypersphere hidden layer
  Slp,   // single-layer perceptron
  Mlp,   // perceptron hidden layer
  Rbf,   // k-means centres, Gaussian units, least-squares output
};
const char* to_string(ModelKind kind);
bool single_layer(ModelKind kind);

namespace detail {
// A field of a base of O as a member of O, for options structs that extend
// the algorithm's.
template <class O, class F, class B>
constexpr F O::*member_of(F B::*member) {
  return static_cast<F O::*>(member);
}
}  // namespace detail

struct ClassifierOptions : TrainingOptions, RbfOptions {
  ModelKind network = ModelKind::Mlhp;
  int hidden = 4;  // hidden neurons; RBF: centres
  CodeKind code = CodeKind::Binary;
  // The output layer of MLHP (MLP's is always perceptrons).
  NeuronKind mlhp_output = NeuronKind::Perceptron;
  double slope = 1.0;
  int restarts = 1;
  // Ends training (and further restarts) once every training sample is
  // classified correctly.
  bool stop_when_correct = false;
  ScalingKind scaling = ScalingKind::Standardize;
  std::uint64_t seed = 1;

  template <class Schema>
  static void describe(Schema& s) {
    describe_fields<ClassifierOptions>(s);
  }

  // The fields as parameters of O, ClassifierOptions or an options struct
  // derived from it.
  template <class O, class Schema>
  static void describe_fields(Schema& s) {
    using detail::member_of;
    s.field("network", member_of<O>(&ClassifierOptions::network), "the classifier",
            {{"slhp", ModelKind::Slhp},
             {"mlhp", ModelKind::Mlhp},
             {"slp", ModelKind::Slp},
             {"mlp", ModelKind::Mlp},
             {"rbf", ModelKind::Rbf}});
    s.field("hidden", member_of<O>(&ClassifierOptions::hidden),
            "neurons in the hidden layer (mlhp, mlp) or RBF centres (rbf); slhp and slp have none")
        .range(1, 10000);
    s.field("code", member_of<O>(&ClassifierOptions::code),
            "output coding: one neuron a class, or classes in binary (three classes on two neurons)",
            {{"one_hot", CodeKind::OneHot}, {"binary", CodeKind::Binary}});
    s.field("mlhp_output", member_of<O>(&ClassifierOptions::mlhp_output), "the output neurons of an mlhp",
            {{"perceptron", NeuronKind::Perceptron}, {"hypersphere", NeuronKind::Hypersphere}});
    s.field("slope", member_of<O>(&ClassifierOptions::slope), "lambda of the sigmoid 1 / (1 + exp(-lambda z))")
        .range(1e-3, 1e3);
    s.field("optimizer", member_of<O>(&ClassifierOptions::optimizer),
            "Levenberg-Marquardt steps on the back-propagated Jacobian, or iRprop+ on the gradient",
            {{"levenberg_marquardt", Optimizer::LevenbergMarquardt}, {"rprop", Optimizer::Rprop}});
    s.field("loss", member_of<O>(&ClassifierOptions::loss), "training loss",
            {{"squared_error", Loss::SquaredError}, {"cross_entropy", Loss::CrossEntropy}});
    s.field("iterations", member_of<O>(&ClassifierOptions::iterations), "training iterations (epochs) at most")
        .range(1, 10000000);
    s.field("weight_decay", member_of<O>(&ClassifierOptions::weight_decay), "1/2 weight_decay |w|^2 in the loss")
        .minimum(0);
    s.field("tolerance", member_of<O>(&ClassifierOptions::tolerance), "stop below this loss per sample")
        .minimum(0);
    s.field("restarts", member_of<O>(&ClassifierOptions::restarts),
            "random initialisations (rbf: k-means starts); the one with the fewest training errors, then the "
            "lowest loss, is kept")
        .range(1, 10000);
    s.field("stop_when_correct", member_of<O>(&ClassifierOptions::stop_when_correct),
            "stop training, and restarting, once every training sample is classified correctly");
    s.field("scaling", member_of<O>(&ClassifierOptions::scaling),
            "features as they are, centred, or centred and divided by their standard deviation (on the training "
            "data); features that share a unit keep their metric with centre",
            {{"none", ScalingKind::None}, {"centre", ScalingKind::Centre}, {"standardize", ScalingKind::Standardize}});
    s.field("seed", member_of<O>(&ClassifierOptions::seed), "of the initial weights and the k-means start");
    s.field("width_scale", member_of<O>(&ClassifierOptions::width_scale),
            "rbf: a unit's width is this times its mean distance to its nearest centres")
        .range(1e-6, 1e6);
    s.field("width_neighbours", member_of<O>(&ClassifierOptions::width_neighbours),
            "rbf: how many nearest centres set a unit's width")
        .range(1, 1000);
    s.field("ridge", member_of<O>(&ClassifierOptions::ridge), "rbf: Tikhonov term of the output weights")
        .minimum(0);
    s.field("kmeans_iterations", member_of<O>(&ClassifierOptions::kmeans_iterations),
            "rbf: Lloyd iterations at most")
        .range(1, 100000);
    s.rule("loss", [](const O& o) -> std::string {
      return o.loss == Loss::CrossEntropy && o.optimizer == Optimizer::LevenbergMarquardt
                 ? "cross_entropy needs optimizer: rprop (Levenberg-Marquardt minimises the squared error)"
                 : "";
    });
  }
};

struct ClassifierTraining {
  double loss = 0.0;           // the kept restart's final loss (squared error for rbf)
  int iterations = 0;          // the kept restart's; 0 for rbf
  int restart = 0;             // which restart was kept
  int training_errors = 0;
};

class Classifier {
 public:
  ModelKind model = ModelKind::Mlhp;
  Standardization scaling;
  OutputCode code;
  Network network;  // every model but rbf
  RbfNetwork rbf;   // rbf
  std::vector<std::string> feature_names;
  std::vector<std::string> class_names;

  Eigen::Index inputs() const { return Eigen::Index(feature_names.size()); }
  // The output neurons' values, one input row (unscaled features) a row.
  Eigen::MatrixXd outputs(const Eigen::MatrixXd& x) const;
  OutputCode::Decision predict(const Eigen::VectorXd& x) const;
  std::vector<OutputCode::Decision> predict(const Eigen::MatrixXd& x) const;
  // Samples the output code calls wrong (OutputCode::correct).
  int errors(const Dataset& data) const;
  // Hidden neurons, or RBF centres; 0 for single-layer networks.
  Eigen::Index hidden_units() const;
};

// Throws DataError for a data set too small for the options (fewer samples
// than RBF centres, a single class).
Classifier train_classifier(const Dataset& data, const ClassifierOptions& options,
                            ClassifierTraining* report = nullptr);

}  // namespace visatec::classify
