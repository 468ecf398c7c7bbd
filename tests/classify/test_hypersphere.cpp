// The hypersphere neuron against its analytic definition (seed 3.1.2-3.1.3).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "visatec/classify/hypersphere.hpp"
#include "visatec/classify/neuron.hpp"

using namespace visatec::classify;

TEST_CASE("classify: a point inside or outside a known sphere is classified analytically", "[classify][hypersphere]") {
  const Eigen::Vector3d c(1.0, 2.0, -1.0);
  const double r = 1.5;
  for (const double kappa : {2.0, 0.5, -3.0}) {
    const Eigen::VectorXd s = hypersphere_weights(c, r * r, kappa);
    const Eigen::Vector3d directions[] = {{1, 0, 0}, {0.6, -0.8, 0}, {0.48, 0.6, -0.64}};
    for (const auto& u : directions)
      for (const double d : {0.0, 0.3, 1.2, 1.4999, 1.5001, 2.0, 7.0}) {
        const Eigen::VectorXd x = c + d * u;
        // X . S = kappa * -1/2 (|x - c|^2 - r^2), eq. (3.2).
        const double expected = -0.5 * kappa * (d * d - r * r);
        CHECK(propagate(NeuronKind::Hypersphere, s, x) == Approx(expected).margin(1e-12));
        const double y = neuron_output(NeuronKind::Hypersphere, s, x, 1.7);
        CHECK(y == Approx(1.0 / (1.0 + std::exp(-1.7 * expected))).margin(1e-15));
        // Inside is class I for kappa > 0; a negative scale swaps the sides.
        CHECK((y > 0.5) == ((d < r) == (kappa > 0)));
      }
    const HypersphereGeometry g = hypersphere_geometry(s);
    CHECK_FALSE(g.plane);
    CHECK((g.centre - c).norm() < 1e-12);
    CHECK(g.radius_squared == Approx(r * r));
    CHECK(g.scale == Approx(kappa));
  }
}

TEST_CASE("classify: the embedding is the conformal scalar product", "[classify][hypersphere]") {
  // X . Y = -1/2 (x - y)^2 for two embedded points (a sphere of radius 0).
  const Eigen::Vector2d x(0.3, -2.0), y(1.1, 0.7);
  CHECK(propagate(NeuronKind::Hypersphere, hypersphere_weights(y, 0.0), x) ==
        Approx(-0.5 * (x - y).squaredNorm()));
  // X - Y is the plane half way between x and y: zero at the midpoint.
  const Eigen::VectorXd plane = hypersphere_weights(x, 0.0) - hypersphere_weights(y, 0.0);
  CHECK(plane(3) == 0.0);
  CHECK(propagate(NeuronKind::Hypersphere, plane, 0.5 * (x + y)) == Approx(0.0).margin(1e-12));
  CHECK(propagate(NeuronKind::Hypersphere, plane, x) > 0.0);
  // An imaginary radius includes no point.
  const Eigen::VectorXd imaginary = hypersphere_weights(y, -0.25);
  for (double t = -3; t <= 3; t += 0.25) CHECK(propagate(NeuronKind::Hypersphere, imaginary, y + Eigen::Vector2d(t, t)) < 0);
  CHECK(hypersphere_geometry(imaginary).radius_squared == Approx(-0.25));
}

TEST_CASE("classify: an infinite radius gives the perceptron's output", "[classify][hypersphere]") {
  const Eigen::Vector3d p(0.5, -1.0, 2.0);
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 2.0, -2.0).normalized();
  // The perceptron of the plane u . (x - p) = 0: weights (u, u . p).
  const Eigen::VectorXd perceptron = (Eigen::VectorXd(4) << u, u.dot(p)).finished();
  const Eigen::VectorXd plane = tangent_hypersphere_weights(p, u, std::numeric_limits<double>::infinity());
  CHECK(hypersphere_geometry(plane).plane);
  double previous = std::numeric_limits<double>::infinity();
  for (const double radius : {1e2, 1e4, 1e6, 1e12}) {
    const Eigen::VectorXd sphere = tangent_hypersphere_weights(p, u, radius);
    double worst = 0.0;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) {
        const Eigen::Vector3d x = p + Eigen::Vector3d(0.5 * i, 0.5 * j, 0.25 * (i - j));
        const double y = neuron_output(NeuronKind::Perceptron, perceptron, x);
        worst = std::max(worst, std::abs(neuron_output(NeuronKind::Hypersphere, sphere, x) - y));
        CHECK(std::abs(neuron_output(NeuronKind::Hypersphere, plane, x) - y) <= 1e-15);
      }
    // X . S = u . (x - p) - |x - p|^2 / (2 R): the gap shrinks as 1 / R.
    CHECK(worst < previous);
    previous = worst;
    if (radius >= 1e12) CHECK(worst <= 1e-9);
  }
}
