#pragma once
// A feed-forward network of perceptron or hypersphere layers with sigmoidal
// activations: SLP and SLHP are one layer, MLP and MLHP a hidden layer and an
// output layer (seed 3.1.3-3.1.4). Samples are the rows of a matrix. The
// gradient and the Jacobian come from back-propagation through the embedding:
// a hypersphere layer's extra input -1/2 |a|^2 sends -a times its weight back.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "visatec/classify/neuron.hpp"

namespace visatec::classify {

class Random;

struct Layer {
  NeuronKind kind = NeuronKind::Hypersphere;
  Eigen::MatrixXd weights;  // one neuron a row, embedded_size(kind, inputs) columns

  Eigen::Index inputs() const { return weights.cols() - (kind == NeuronKind::Hypersphere ? 2 : 1); }
  Eigen::Index neurons() const { return weights.rows(); }
};

enum class Loss {
  SquaredError,  // 1/2 sum (y - t)^2
  CrossEntropy,  // -sum t log y + (1 - t) log (1 - y)
};

class Network {
 public:
  std::vector<Layer> layers;
  double slope = 1.0;  // lambda of every sigmoid

  Eigen::Index inputs() const { return layers.front().inputs(); }
  Eigen::Index outputs() const { return layers.back().neurons(); }

  // One output row per input row.
  Eigen::MatrixXd forward(const Eigen::MatrixXd& x) const;

  // All weights, layer by layer, each row-major.
  Eigen::Index parameter_count() const;
  Eigen::VectorXd parameters() const;
  void set_parameters(const Eigen::VectorXd& parameters);

  // The loss summed over samples (not averaged), and its gradient.
  double loss(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Loss kind,
              Eigen::VectorXd* gradient = nullptr) const;

  // Residuals y - t (sample-major: row i output k at i * outputs + k) and their
  // Jacobian with respect to parameters(), for Gauss-Newton steps.
  void residuals(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Eigen::VectorXd& residual,
                 Eigen::MatrixXd& jacobian) const;
};

// Initial weights drawn from the training inputs (rows of `x`): a hypersphere
// neuron is centred on a random sample with a radius of about the data's
// spread and a random sign, a perceptron is a plane through a random sample
// with a random normal; both scaled so that the sigmoid starts in its slope.
Layer initial_layer(NeuronKind kind, Eigen::Index neurons, const Eigen::MatrixXd& x, Random& random);

// Layers of the given sizes; hidden layers are `hidden_kind`, the last one
// `output_kind`. The inputs a later layer sees are the earlier layer's outputs
// on `x`.
Network initial_network(const Eigen::MatrixXd& x, const std::vector<Eigen::Index>& hidden, Eigen::Index outputs,
                        NeuronKind hidden_kind, NeuronKind output_kind, double slope, Random& random);

}  // namespace visatec::classify
