#pragma once
// A radial basis function network (the seed's comparison in 3.1.3-3.1.4):
// Gaussian units exp(-|x - c_j|^2 / (2 sigma_j^2)) with centres from k-means,
// widths from the distances between centres, and a linear output layer with
// a bias whose weights are the least-squares solution for the targets.
#include <cstdint>

#include <Eigen/Core>

namespace visatec::classify {

struct RbfOptions {
  // sigma_j = width_scale * the mean distance from c_j to its `width_neighbours`
  // nearest other centres (one centre: the RMS distance of the data to it).
  double width_scale = 1.0;
  int width_neighbours = 2;
  double ridge = 1e-8;  // Tikhonov term of the least-squares output weights
  int kmeans_iterations = 100;
};

class RbfNetwork {
 public:
  Eigen::MatrixXd centres;      // one centre a row
  Eigen::VectorXd widths;       // sigma_j
  Eigen::MatrixXd weights;      // outputs x (centres + 1), the last column the bias

  Eigen::Index inputs() const { return centres.cols(); }
  Eigen::Index outputs() const { return weights.rows(); }
  Eigen::Index units() const { return centres.rows(); }

  // The hidden units' activations, one sample a row, one unit a column.
  Eigen::MatrixXd hidden(const Eigen::MatrixXd& x) const;
  Eigen::MatrixXd forward(const Eigen::MatrixXd& x) const;
};

RbfNetwork train_rbf(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Eigen::Index units,
                     const RbfOptions& options, std::uint64_t seed);

}  // namespace visatec::classify
