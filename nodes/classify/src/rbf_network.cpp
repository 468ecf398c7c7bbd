#include "visatec/classify/rbf_network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>

#include "visatec/classify/kmeans.hpp"

namespace visatec::classify {

Eigen::MatrixXd RbfNetwork::hidden(const Eigen::MatrixXd& x) const {
  if (x.cols() != inputs())
    throw std::invalid_argument("classify::RbfNetwork: " + std::to_string(x.cols()) + " inputs, the network takes " +
                                std::to_string(inputs()));
  Eigen::MatrixXd d = -2.0 * x * centres.transpose();
  d.colwise() += x.rowwise().squaredNorm();
  d.rowwise() += centres.rowwise().squaredNorm().transpose();
  d = d.cwiseMax(0.0);
  const Eigen::RowVectorXd factor = (-0.5 / widths.array().square()).matrix().transpose();
  return (d.array().rowwise() * factor.array()).exp().matrix();
}

Eigen::MatrixXd RbfNetwork::forward(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd h = hidden(x);
  Eigen::MatrixXd y = h * weights.leftCols(units()).transpose();
  y.rowwise() += weights.col(units()).transpose();
  return y;
}

RbfNetwork train_rbf(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Eigen::Index units,
                     const RbfOptions& options, std::uint64_t seed) {
  if (units < 1 || units > x.rows())
    throw std::invalid_argument("classify::train_rbf: " + std::to_string(units) + " centres for " +
                                std::to_string(x.rows()) + " samples");
  RbfNetwork net;
  net.centres = kmeans(x, units, seed, options.kmeans_iterations).centres;
  net.widths.resize(units);
  if (units == 1) {
    net.widths(0) = std::sqrt((x.rowwise() - net.centres.row(0)).rowwise().squaredNorm().mean());
  } else {
    const Eigen::Index neighbours = std::min<Eigen::Index>(options.width_neighbours, units - 1);
    for (Eigen::Index j = 0; j < units; ++j) {
      std::vector<double> d;
      d.reserve(std::size_t(units - 1));
      for (Eigen::Index i = 0; i < units; ++i)
        if (i != j) d.push_back((net.centres.row(i) - net.centres.row(j)).norm());
      std::partial_sort(d.begin(), d.begin() + neighbours, d.end());
      double sum = 0.0;
      for (Eigen::Index i = 0; i < neighbours; ++i) sum += d[std::size_t(i)];
      net.widths(j) = sum / double(neighbours);
    }
  }
  // Coincident centres would give zero widths.
  const double floor = std::max(1e-9, 1e-6 * net.widths.maxCoeff());
  net.widths = (options.width_scale * net.widths.array()).cwiseMax(floor).matrix();
  // Least squares for [H 1] W^T = T, regularised so that nearly equal units
  // still give a solution.
  Eigen::MatrixXd design(x.rows(), units + 1);
  design.leftCols(units) = net.hidden(x);
  design.col(units).setOnes();
  Eigen::MatrixXd normal = design.transpose() * design;
  normal.diagonal().array() += options.ridge * std::max(1.0, normal.diagonal().maxCoeff());
  net.weights = normal.ldlt().solve(design.transpose() * targets).transpose();
  return net;
}

}  // namespace visatec::classify
