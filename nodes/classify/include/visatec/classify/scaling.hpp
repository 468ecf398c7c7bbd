#pragma once
// Per-feature standardisation, fitted on the training data and kept in the
// model: the hypersphere neurons' radii and the RBF widths are distances, so
// features are brought to comparable units first.
#include <Eigen/Core>

namespace visatec::classify {

struct Standardization {
  Eigen::RowVectorXd mean;
  Eigen::RowVectorXd scale;  // 1 / standard deviation (1 for a constant feature)

  static Standardization fit(const Eigen::MatrixXd& x);
  static Standardization identity(Eigen::Index dimensions);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const;
};

}  // namespace visatec::classify
