#pragma once
// Per-feature scaling, fitted on the training data and kept in the model. The
// hypersphere neurons' radii and the RBF widths are distances: features of
// different units are standardised to comparable ones; features that share a
// unit (Iris, in cm) keep their metric and are only centred, which also keeps
// a sphere's weights c, 1/2 (c^2 - r^2) small, so that weight decay treats
// its centre and radius alike.
#include <Eigen/Core>

namespace visatec::classify {

enum class ScalingKind {
  None,
  Centre,       // subtract the mean
  Standardize,  // subtract the mean, divide by the standard deviation
};

struct Standardization {
  Eigen::RowVectorXd mean;
  Eigen::RowVectorXd scale;  // 1 / standard deviation (1 for a constant feature)

  static Standardization fit(const Eigen::MatrixXd& x, ScalingKind kind = ScalingKind::Standardize);
  static Standardization identity(Eigen::Index dimensions);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const;
};

}  // namespace visatec::classify
