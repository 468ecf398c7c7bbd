#include "visatec/classify/kmeans.hpp"

#include <limits>
#include <stdexcept>

#include "visatec/classify/random.hpp"

namespace visatec::classify {

namespace {

// Squared distances, one sample a row, one centre a column.
Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& x, const Eigen::MatrixXd& centres) {
  Eigen::MatrixXd d = -2.0 * x * centres.transpose();
  d.colwise() += x.rowwise().squaredNorm();
  d.rowwise() += centres.rowwise().squaredNorm().transpose();
  return d.cwiseMax(0.0);
}

}  // namespace

KMeansResult kmeans(const Eigen::MatrixXd& x, Eigen::Index k, std::uint64_t seed, int max_iterations) {
  const Eigen::Index n = x.rows();
  if (k < 1 || k > n)
    throw std::invalid_argument("classify::kmeans: " + std::to_string(k) + " centres for " + std::to_string(n) +
                                " samples");
  Random random(seed);
  KMeansResult result;
  Eigen::MatrixXd& c = result.centres;
  c.resize(k, x.cols());
  // k-means++: each next centre drawn with probability proportional to the
  // squared distance to the nearest centre so far.
  c.row(0) = x.row(Eigen::Index(random.index(std::size_t(n))));
  Eigen::VectorXd nearest = (x.rowwise() - c.row(0)).rowwise().squaredNorm();
  for (Eigen::Index j = 1; j < k; ++j) {
    const double total = nearest.sum();
    Eigen::Index pick = 0;
    if (total > 0.0) {
      double u = random.uniform() * total;
      for (pick = 0; pick < n - 1; ++pick) {
        u -= nearest(pick);
        if (u < 0.0) break;
      }
    } else {
      pick = Eigen::Index(random.index(std::size_t(n)));
    }
    c.row(j) = x.row(pick);
    nearest = nearest.cwiseMin((x.rowwise() - c.row(j)).rowwise().squaredNorm());
  }
  result.assignment = Eigen::VectorXi::Constant(n, -1);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::MatrixXd d = squared_distances(x, c);
    bool changed = false;
    Eigen::VectorXd best(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index j;
      best(i) = d.row(i).minCoeff(&j);
      if (result.assignment(i) != int(j)) {
        result.assignment(i) = int(j);
        changed = true;
      }
    }
    result.iterations = it + 1;
    if (!changed && it > 0) break;
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, x.cols());
    Eigen::VectorXi counts = Eigen::VectorXi::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.row(result.assignment(i)) += x.row(i);
      counts(result.assignment(i)) += 1;
    }
    for (Eigen::Index j = 0; j < k; ++j) {
      if (counts(j) > 0) {
        c.row(j) = sums.row(j) / double(counts(j));
      } else {
        Eigen::Index far;
        best.maxCoeff(&far);
        c.row(j) = x.row(far);
        best(far) = 0.0;
      }
    }
  }
  const Eigen::MatrixXd d = squared_distances(x, c);
  result.inertia = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index j;
    result.inertia += d.row(i).minCoeff(&j);
    result.assignment(i) = int(j);
  }
  return result;
}

}  // namespace visatec::classify
