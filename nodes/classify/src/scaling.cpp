#include "visatec/classify/scaling.hpp"

#include <cmath>

namespace visatec::classify {

Standardization Standardization::fit(const Eigen::MatrixXd& x, ScalingKind kind) {
  if (kind == ScalingKind::None) return identity(x.cols());
  Standardization s;
  s.mean = x.colwise().mean();
  const Eigen::RowVectorXd variance = (x.rowwise() - s.mean).array().square().colwise().mean().matrix();
  s.scale.setOnes(x.cols());
  if (kind == ScalingKind::Centre) return s;
  for (Eigen::Index j = 0; j < x.cols(); ++j) s.scale(j) = variance(j) > 0.0 ? 1.0 / std::sqrt(variance(j)) : 1.0;
  return s;
}

Standardization Standardization::identity(Eigen::Index dimensions) {
  return {Eigen::RowVectorXd::Zero(dimensions), Eigen::RowVectorXd::Ones(dimensions)};
}

Eigen::MatrixXd Standardization::apply(const Eigen::MatrixXd& x) const {
  return ((x.rowwise() - mean).array().rowwise() * scale.array()).matrix();
}

}  // namespace visatec::classify
