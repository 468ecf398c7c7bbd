#include "visatec/classify/network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "visatec/classify/random.hpp"

namespace visatec::classify {

namespace {

// What back-propagation needs from the forward pass: each layer's embedded
// input and output, and the last layer's propagation values.
struct Pass {
  std::vector<Eigen::MatrixXd> embedded;  // layer l's embedded input
  std::vector<Eigen::MatrixXd> outputs;   // layer l's activations
  Eigen::MatrixXd last_z;                 // the output layer's X~ . S~
};

Eigen::MatrixXd activate(const Eigen::MatrixXd& z, double slope) {
  return z.unaryExpr([slope](double v) { return 1.0 / (1.0 + std::exp(-slope * v)); });
}

Pass run(const Network& net, const Eigen::MatrixXd& x) {
  if (net.layers.empty()) throw std::invalid_argument("classify::Network: no layers");
  if (x.cols() != net.inputs())
    throw std::invalid_argument("classify::Network: " + std::to_string(x.cols()) + " inputs, the network takes " +
                                std::to_string(net.inputs()));
  Pass p;
  const std::size_t count = net.layers.size();
  p.embedded.reserve(count);
  p.outputs.reserve(count);
  const Eigen::MatrixXd* input = &x;
  for (std::size_t l = 0; l < count; ++l) {
    const Layer& layer = net.layers[l];
    p.embedded.push_back(embed_rows(layer.kind, *input));
    Eigen::MatrixXd z = p.embedded.back() * layer.weights.transpose();
    p.outputs.push_back(activate(z, net.slope));
    if (l + 1 == count) p.last_z = std::move(z);
    input = &p.outputs.back();
  }
  return p;
}

// Back-propagates dL/dZ of the output layer; calls visit(l, delta_l) for
// every layer from the last to the first, delta_l = dL/dZ_l (samples x neurons).
template <class Visit>
void backward(const Network& net, const Pass& p, Eigen::MatrixXd delta, Visit&& visit) {
  for (std::size_t l = net.layers.size(); l-- > 0;) {
    visit(l, delta);
    if (l == 0) break;
    const Layer& layer = net.layers[l];
    const Eigen::MatrixXd& a = p.outputs[l - 1];  // this layer's input
    const Eigen::Index m = a.cols();
    const Eigen::MatrixXd de = delta * layer.weights;  // dL/d(embedded input)
    Eigen::MatrixXd da = de.leftCols(m);
    // The embedded input's last component is -1/2 |a|^2: d/da = -a.
    if (layer.kind == NeuronKind::Hypersphere) da.array() -= a.array().colwise() * de.col(m + 1).array();
    delta = (da.array() * (net.slope * a.array() * (1.0 - a.array()))).matrix();
  }
}

double softplus(double u) { return std::max(u, 0.0) + std::log1p(std::exp(-std::abs(u))); }

}  // namespace

Eigen::MatrixXd Network::forward(const Eigen::MatrixXd& x) const { return run(*this, x).outputs.back(); }

Eigen::Index Network::parameter_count() const {
  Eigen::Index n = 0;
  for (const Layer& l : layers) n += l.weights.size();
  return n;
}

Eigen::VectorXd Network::parameters() const {
  Eigen::VectorXd w(parameter_count());
  Eigen::Index offset = 0;
  for (const Layer& l : layers)
    for (Eigen::Index r = 0; r < l.weights.rows(); ++r) {
      w.segment(offset, l.weights.cols()) = l.weights.row(r).transpose();
      offset += l.weights.cols();
    }
  return w;
}

void Network::set_parameters(const Eigen::VectorXd& w) {
  if (w.size() != parameter_count()) throw std::invalid_argument("classify::Network: wrong parameter count");
  Eigen::Index offset = 0;
  for (Layer& l : layers)
    for (Eigen::Index r = 0; r < l.weights.rows(); ++r) {
      l.weights.row(r) = w.segment(offset, l.weights.cols()).transpose();
      offset += l.weights.cols();
    }
}

double Network::loss(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Loss kind,
                     Eigen::VectorXd* gradient) const {
  const Pass p = run(*this, x);
  const Eigen::MatrixXd& y = p.outputs.back();
  if (targets.rows() != y.rows() || targets.cols() != y.cols())
    throw std::invalid_argument("classify::Network::loss: targets do not match the outputs");
  double value = 0.0;
  Eigen::MatrixXd delta;
  if (kind == Loss::SquaredError) {
    const Eigen::MatrixXd e = y - targets;
    value = 0.5 * e.squaredNorm();
    if (gradient) delta = (e.array() * (slope * y.array() * (1.0 - y.array()))).matrix();
  } else {
    // From the logits, so that saturated outputs give finite losses.
    for (Eigen::Index i = 0; i < y.rows(); ++i)
      for (Eigen::Index k = 0; k < y.cols(); ++k) {
        const double u = slope * p.last_z(i, k), t = targets(i, k);
        value += t * softplus(-u) + (1.0 - t) * softplus(u);
      }
    if (gradient) delta = slope * (y - targets);
  }
  if (gradient) {
    gradient->resize(parameter_count());
    std::vector<Eigen::Index> offsets(layers.size(), 0);
    for (std::size_t l = 1; l < layers.size(); ++l) offsets[l] = offsets[l - 1] + layers[l - 1].weights.size();
    backward(*this, p, std::move(delta), [&](std::size_t l, const Eigen::MatrixXd& d) {
      const Eigen::MatrixXd g = d.transpose() * p.embedded[l];  // neurons x embedded inputs
      const Eigen::Index cols = g.cols();
      for (Eigen::Index r = 0; r < g.rows(); ++r) gradient->segment(offsets[l] + r * cols, cols) = g.row(r).transpose();
    });
  }
  return value;
}

void Network::residuals(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets, Eigen::VectorXd& residual,
                        Eigen::MatrixXd& jacobian) const {
  const Pass p = run(*this, x);
  const Eigen::MatrixXd& y = p.outputs.back();
  if (targets.rows() != y.rows() || targets.cols() != y.cols())
    throw std::invalid_argument("classify::Network::residuals: targets do not match the outputs");
  const Eigen::Index n = y.rows(), outputs_count = y.cols();
  residual.resize(n * outputs_count);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < outputs_count; ++k) residual(i * outputs_count + k) = y(i, k) - targets(i, k);
  jacobian.setZero(n * outputs_count, parameter_count());
  std::vector<Eigen::Index> offsets(layers.size(), 0);
  for (std::size_t l = 1; l < layers.size(); ++l) offsets[l] = offsets[l - 1] + layers[l - 1].weights.size();
  const Eigen::ArrayXXd dy = slope * y.array() * (1.0 - y.array());
  for (Eigen::Index k = 0; k < outputs_count; ++k) {
    Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(n, outputs_count);
    delta.col(k) = dy.col(k).matrix();
    backward(*this, p, std::move(delta), [&](std::size_t l, const Eigen::MatrixXd& d) {
      const Eigen::MatrixXd& e = p.embedded[l];
      const Eigen::Index cols = e.cols();
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < d.cols(); ++j)
          if (d(i, j) != 0.0)
            jacobian.row(i * outputs_count + k).segment(offsets[l] + j * cols, cols) = d(i, j) * e.row(i);
    });
  }
}

Layer initial_layer(NeuronKind kind, Eigen::Index neurons, const Eigen::MatrixXd& x, Random& random) {
  const Eigen::Index n = x.cols();
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const double spread = std::max(std::sqrt((x.rowwise() - mean).rowwise().squaredNorm().mean()), 1e-6);
  Layer layer;
  layer.kind = kind;
  layer.weights.resize(neurons, embedded_size(kind, n));
  for (Eigen::Index j = 0; j < neurons; ++j) {
    const Eigen::VectorXd p = x.row(Eigen::Index(random.index(std::size_t(x.rows())))).transpose();
    if (kind == NeuronKind::Hypersphere) {
      // z = 1/2 kappa (r^2 - d^2) = +-2 at the centre and at d = sqrt(2) r.
      const double r = spread * random.uniform(0.3, 1.0);
      const double kappa = (random.uniform() < 0.5 ? -4.0 : 4.0) / (r * r);
      layer.weights.row(j).head(n) = kappa * p.transpose();
      layer.weights(j, n) = kappa * 0.5 * (p.squaredNorm() - r * r);
      layer.weights(j, n + 1) = kappa;
    } else {
      Eigen::VectorXd u(n);
      for (Eigen::Index i = 0; i < n; ++i) u(i) = random.normal();
      u /= std::max(u.norm(), 1e-12);
      // z = a u . (x - p) = 2 at the data's spread from the plane.
      const double a = 2.0 / spread;
      layer.weights.row(j).head(n) = a * u.transpose();
      layer.weights(j, n) = a * u.dot(p);
    }
  }
  return layer;
}

Network initial_network(const Eigen::MatrixXd& x, const std::vector<Eigen::Index>& hidden, Eigen::Index outputs,
                        NeuronKind hidden_kind, NeuronKind output_kind, double slope, Random& random) {
  Network net;
  net.slope = slope;
  Eigen::MatrixXd input = x;
  for (Eigen::Index h : hidden) {
    net.layers.push_back(initial_layer(hidden_kind, h, input, random));
    Network upto = net;
    upto.slope = 1.0;
    input = upto.forward(x);
  }
  net.layers.push_back(initial_layer(output_kind, outputs, input, random));
  // The weights were set for lambda = 1.
  for (Layer& l : net.layers) l.weights /= slope;
  return net;
}

}  // namespace visatec::classify
