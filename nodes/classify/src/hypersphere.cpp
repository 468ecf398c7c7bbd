#include "visatec/classify/hypersphere.hpp"

#include <cmath>

namespace visatec::classify {

Eigen::VectorXd hypersphere_weights(const Eigen::VectorXd& centre, double radius_squared, double scale) {
  const Eigen::Index n = centre.size();
  Eigen::VectorXd s(n + 2);
  s.head(n) = scale * centre;
  s(n) = scale * 0.5 * (centre.squaredNorm() - radius_squared);
  s(n + 1) = scale;
  return s;
}

Eigen::VectorXd hyperplane_weights(const Eigen::VectorXd& normal, double offset) {
  const Eigen::Index n = normal.size();
  Eigen::VectorXd s(n + 2);
  s.head(n) = normal;
  s(n) = offset;
  s(n + 1) = 0.0;
  return s;
}

Eigen::VectorXd tangent_hypersphere_weights(const Eigen::VectorXd& point, const Eigen::VectorXd& inward,
                                            double radius) {
  // kappa (c, 1/2 (c^2 - R^2), 1) with c = p + R u, kappa = 1 / R, expanded so
  // that no term grows with R: c^2 - R^2 = p^2 + 2 R u . p.
  const double k = std::isinf(radius) ? 0.0 : 1.0 / radius;
  const Eigen::Index n = point.size();
  Eigen::VectorXd s(n + 2);
  s.head(n) = inward + k * point;
  s(n) = inward.dot(point) + 0.5 * k * point.squaredNorm();
  s(n + 1) = k;
  return s;
}

HypersphereGeometry hypersphere_geometry(const Eigen::VectorXd& weights) {
  const Eigen::Index n = weights.size() - 2;
  HypersphereGeometry g;
  const double kappa = weights(n + 1);
  if (kappa == 0.0) {
    g.plane = true;
    g.centre = weights.head(n);
    g.offset = weights(n);
    return g;
  }
  g.scale = kappa;
  g.centre = weights.head(n) / kappa;
  g.radius_squared = g.centre.squaredNorm() - 2.0 * weights(n) / kappa;
  return g;
}

}  // namespace visatec::classify
