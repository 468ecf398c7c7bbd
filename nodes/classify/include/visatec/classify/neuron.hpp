#pragma once
// The hypersphere neuron (seed 3.1.2-3.1.3, Banarer and Perwass). A data vector
// x in R^n is embedded in conformal space as X = x + 1/2 x^2 e_inf + e_0 and a
// hypersphere with centre c and radius r as S = c + 1/2 (c^2 - r^2) e_inf + e_0,
// so that X . S = -1/2 (|x - c|^2 - r^2): positive inside, zero on and negative
// outside the sphere. In R^(n+2) the same scalar product is the dot product of
//   X~ = (x_1 .. x_n, -1, -1/2 |x|^2)   and   S~ = (c_1 .. c_n, 1/2 (c^2 - r^2), 1),
// so the neuron is a perceptron with a second bias input, and its weights
// s_1 .. s_(n+2) are trained as independent components: s_(n+2) is the scale
// kappa, a negative scale swaps inside and outside, s_(n+2) = 0 is a hyperplane
// (the standard perceptron) and c^2 - 2 s_(n+1) / kappa < 0 an imaginary radius.
// The activation is the sigmoid sigma(lambda, z) = 1 / (1 + exp(-lambda z)).
#include <cmath>

#include <Eigen/Core>

namespace visatec::classify {

enum class NeuronKind {
  Perceptron,   // z = w . x - b: weights (w, b)
  Hypersphere,  // z = X~ . S~: weights (s_1 .. s_(n+2))
};

// The length of the embedded input, and of a neuron's weight vector.
inline Eigen::Index embedded_size(NeuronKind kind, Eigen::Index inputs) {
  return inputs + (kind == NeuronKind::Hypersphere ? 2 : 1);
}

// (x, -1) for a perceptron, (x, -1, -1/2 |x|^2) for a hypersphere neuron.
Eigen::VectorXd embed(NeuronKind kind, const Eigen::VectorXd& x);
// The same for every row of `x` (one sample a row).
Eigen::MatrixXd embed_rows(NeuronKind kind, const Eigen::MatrixXd& x);

// The propagation function X~ . S~ (the neuron's input to its activation).
double propagate(NeuronKind kind, const Eigen::VectorXd& weights, const Eigen::VectorXd& x);

inline double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// sigma(lambda, X~ . S~).
inline double neuron_output(NeuronKind kind, const Eigen::VectorXd& weights, const Eigen::VectorXd& x,
                            double slope = 1.0) {
  return sigmoid(slope * propagate(kind, weights, x));
}

}  // namespace visatec::classify
