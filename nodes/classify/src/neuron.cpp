#include "visatec/classify/neuron.hpp"

namespace visatec::classify {

Eigen::VectorXd embed(NeuronKind kind, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd e(embedded_size(kind, n));
  e.head(n) = x;
  e(n) = -1.0;
  if (kind == NeuronKind::Hypersphere) e(n + 1) = -0.5 * x.squaredNorm();
  return e;
}

Eigen::MatrixXd embed_rows(NeuronKind kind, const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.cols();
  Eigen::MatrixXd e(x.rows(), embedded_size(kind, n));
  e.leftCols(n) = x;
  e.col(n).setConstant(-1.0);
  if (kind == NeuronKind::Hypersphere) e.col(n + 1) = -0.5 * x.rowwise().squaredNorm();
  return e;
}

double propagate(NeuronKind kind, const Eigen::VectorXd& weights, const Eigen::VectorXd& x) {
  return weights.dot(embed(kind, x));
}

}  // namespace visatec::classify
