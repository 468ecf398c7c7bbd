#pragma once
// k-means clustering (Lloyd's iterations from a k-means++ start), deterministic
// from the seed; the centres of an RBF network.
#include <cstdint>

#include <Eigen/Core>

namespace visatec::classify {

struct KMeansResult {
  Eigen::MatrixXd centres;           // k rows
  Eigen::VectorXi assignment;        // the centre of each sample
  double inertia = 0.0;              // sum of squared distances to the centres
  int iterations = 0;
};

// k <= number of rows of x. An emptied cluster restarts at the sample farthest
// from its centre.
KMeansResult kmeans(const Eigen::MatrixXd& x, Eigen::Index k, std::uint64_t seed, int max_iterations = 100);

}  // namespace visatec::classify
