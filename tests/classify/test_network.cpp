// Back-propagation through perceptron and hypersphere layers against finite
// differences, and the output codes.
#include <catch2/catch.hpp>

#include <cmath>

#include "visatec/classify/network.hpp"
#include "visatec/classify/output_code.hpp"
#include "visatec/classify/random.hpp"

using namespace visatec::classify;

namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Random& random) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = random.normal();
  return m;
}

struct Shape {
  const char* name;
  std::vector<Eigen::Index> hidden;
  NeuronKind hidden_kind, output_kind;
};

}  // namespace

TEST_CASE("classify: gradients match finite differences", "[classify][network]") {
  const Shape shapes[] = {
      {"slhp", {}, NeuronKind::Hypersphere, NeuronKind::Hypersphere},
      {"slp", {}, NeuronKind::Perceptron, NeuronKind::Perceptron},
      {"mlhp", {4}, NeuronKind::Hypersphere, NeuronKind::Perceptron},
      {"mlhp, hypersphere outputs", {3}, NeuronKind::Hypersphere, NeuronKind::Hypersphere},
      {"mlp", {5}, NeuronKind::Perceptron, NeuronKind::Perceptron},
      {"two hidden layers", {3, 2}, NeuronKind::Hypersphere, NeuronKind::Perceptron},
  };
  for (const Shape& shape : shapes)
    for (const Loss loss : {Loss::SquaredError, Loss::CrossEntropy}) {
      CAPTURE(shape.name, int(loss));
      Random random(7);
      const Eigen::MatrixXd x = random_matrix(9, 3, random);
      const Eigen::MatrixXd t = (random_matrix(9, 2, random).array() > 0).cast<double>();
      Network net = initial_network(x, shape.hidden, 2, shape.hidden_kind, shape.output_kind, 1.3, random);
      // Away from the initial values, so that no term is special.
      Eigen::VectorXd w = net.parameters() + 0.2 * random_matrix(net.parameter_count(), 1, random);
      net.set_parameters(w);
      Eigen::VectorXd gradient;
      net.loss(x, t, loss, &gradient);
      const double h = 1e-6;
      for (Eigen::Index i = 0; i < w.size(); ++i) {
        Eigen::VectorXd a = w, b = w;
        a(i) += h;
        b(i) -= h;
        net.set_parameters(a);
        const double la = net.loss(x, t, loss);
        net.set_parameters(b);
        const double lb = net.loss(x, t, loss);
        CHECK(gradient(i) == Approx((la - lb) / (2 * h)).epsilon(1e-5).margin(1e-7));
      }
      net.set_parameters(w);
      if (loss == Loss::SquaredError) {
        // The Jacobian of the residuals, and J^T r is the gradient.
        Eigen::VectorXd r;
        Eigen::MatrixXd jacobian;
        net.residuals(x, t, r, jacobian);
        CHECK((jacobian.transpose() * r - gradient).norm() < 1e-10 * std::max(1.0, gradient.norm()));
        for (Eigen::Index i = 0; i < w.size(); i += 3) {
          Eigen::VectorXd a = w, b = w;
          a(i) += h;
          b(i) -= h;
          net.set_parameters(a);
          const Eigen::MatrixXd ya = net.forward(x);
          net.set_parameters(b);
          const Eigen::MatrixXd yb = net.forward(x);
          for (Eigen::Index s = 0; s < x.rows(); ++s)
            for (Eigen::Index k = 0; k < 2; ++k)
              CHECK(jacobian(s * 2 + k, i) == Approx((ya(s, k) - yb(s, k)) / (2 * h)).epsilon(1e-5).margin(1e-8));
        }
        net.set_parameters(w);
      }
    }
}

TEST_CASE("classify: a single-layer hypersphere network is the neuron of the seed", "[classify][network]") {
  Network net;
  net.slope = 2.0;
  net.layers.push_back({NeuronKind::Hypersphere, Eigen::MatrixXd(1, 4)});
  net.layers[0].weights << 0.5, -1.0, 0.25, 2.0;
  const Eigen::MatrixXd x = (Eigen::MatrixXd(2, 2) << 0.1, 0.2, -1.0, 3.0).finished();
  const Eigen::MatrixXd y = net.forward(x);
  for (int i = 0; i < 2; ++i)
    CHECK(y(i, 0) == Approx(neuron_output(NeuronKind::Hypersphere, net.layers[0].weights.row(0).transpose(),
                                          x.row(i).transpose(), 2.0)));
}

TEST_CASE("classify: output codes as in table 3.1", "[classify][code]") {
  const OutputCode c2(CodeKind::Binary, 3);
  REQUIRE(c2.outputs() == 2);
  CHECK(c2.code(0) == Eigen::Vector2d(1, 0));
  CHECK(c2.code(1) == Eigen::Vector2d(0, 1));
  CHECK(c2.code(2) == Eigen::Vector2d(1, 1));
  CHECK(c2.decide(Eigen::Vector2d(0.9, 0.2)).label == 0);
  CHECK(c2.decide(Eigen::Vector2d(0.9, 0.2)).confidence == Approx(0.6));
  CHECK(c2.correct(Eigen::Vector2d(0.8, 0.7), 2));
  // (0, 0) is no class: the nearest code is named, but it counts as wrong.
  const auto none = c2.decide(Eigen::Vector2d(0.45, 0.1));
  CHECK(none.label == 0);
  CHECK_FALSE(none.decided);
  CHECK(none.confidence == 0.0);
  CHECK_FALSE(c2.correct(Eigen::Vector2d(0.45, 0.1), 0));
  const OutputCode two(CodeKind::Binary, 2);
  CHECK(two.outputs() == 1);
  CHECK(two.decide(Eigen::VectorXd::Constant(1, 0.8)).label == 1);
  const OutputCode c1(CodeKind::OneHot, 3);
  CHECK(c1.outputs() == 3);
  CHECK(c1.decide(Eigen::Vector3d(0.2, 0.4, 0.3)).label == 1);
  CHECK(c1.correct(Eigen::Vector3d(0.2, 0.4, 0.3), 1));
  CHECK(c1.decide(Eigen::Vector3d(0.2, 0.4, 0.3)).confidence == 0.0);
  CHECK(OutputCode(CodeKind::Binary, 5).outputs() == 3);
}
