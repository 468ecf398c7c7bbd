#pragma once
// Hypersphere neuron weights from geometry and back (seed eq. 3.2-3.3): a
// sphere with centre c, radius r and scale kappa is S~ = kappa (c, 1/2 (c^2 - r^2), 1);
// a hyperplane n . x = d is S~ = (n, d, 0). A sphere through a point p with
// inward normal u and radius R, written with kappa = 1/R as
//   S~ = (u + p / R, u . p + |p|^2 / (2 R), 1 / R),
// has X~ . S~ = u . (x - p) - |x - p|^2 / (2 R): it tends to the perceptron of
// the plane u . (x - p) = 0 as R grows, and is that perceptron at R = infinity.
#include <Eigen/Core>

namespace visatec::classify {

// kappa (c, 1/2 (c^2 - r^2), 1). radius_squared < 0 is an imaginary radius.
Eigen::VectorXd hypersphere_weights(const Eigen::VectorXd& centre, double radius_squared, double scale = 1.0);

// (n, d, 0): positive on the side n points to.
Eigen::VectorXd hyperplane_weights(const Eigen::VectorXd& normal, double offset);

// The sphere through `point` whose centre lies at `radius` along `inward`
// (a unit vector), scaled by 1 / radius; radius = infinity gives the plane.
Eigen::VectorXd tangent_hypersphere_weights(const Eigen::VectorXd& point, const Eigen::VectorXd& inward,
                                            double radius);

// What a trained neuron's weights represent.
struct HypersphereGeometry {
  bool plane = false;             // s_(n+2) = 0
  Eigen::VectorXd centre;         // sphere: c = s_(1..n) / kappa; plane: its normal s_(1..n)
  double radius_squared = 0.0;    // sphere: c^2 - 2 s_(n+1) / kappa (negative: imaginary); plane: 0
  double scale = 0.0;             // kappa = s_(n+2); plane: 0
  double offset = 0.0;            // plane: d = s_(n+1); sphere: 0
};
HypersphereGeometry hypersphere_geometry(const Eigen::VectorXd& weights);

}  // namespace visatec::classify
