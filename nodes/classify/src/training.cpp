#include "visatec/classify/training.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace visatec::classify {

namespace {

double decayed(double loss, const Eigen::VectorXd& w, double decay) {
  return decay > 0.0 ? loss + 0.5 * decay * w.squaredNorm() : loss;
}

// Nielsen's damping rule (Madsen, Nielsen and Tingleff, "Methods for
// non-linear least squares problems", 2004, algorithm 3.16).
TrainingResult levenberg_marquardt(Network& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& t,
                                   const TrainingOptions& o, const std::function<bool(const Network&)>& stop) {
  const double samples = double(x.rows());
  Eigen::VectorXd w = net.parameters();
  const Eigen::Index p = w.size();
  Eigen::VectorXd r;
  Eigen::MatrixXd jacobian;
  Eigen::MatrixXd a;
  Eigen::VectorXd g;
  double loss = 0.0;
  auto linearise = [&] {
    net.residuals(x, t, r, jacobian);
    loss = decayed(0.5 * r.squaredNorm(), w, o.weight_decay);
    a.resize(p, p);
    a.setZero();
    a.selfadjointView<Eigen::Lower>().rankUpdate(jacobian.transpose());
    a = a.selfadjointView<Eigen::Lower>();
    g = jacobian.transpose() * r;
    if (o.weight_decay > 0.0) {
      a.diagonal().array() += o.weight_decay;
      g += o.weight_decay * w;
    }
  };
  linearise();
  double mu = 1e-3 * std::max(a.diagonal().maxCoeff(), 1e-12);
  double nu = 2.0;
  TrainingResult result;
  Eigen::LDLT<Eigen::MatrixXd> solver;
  int it = 0;
  for (; it < o.iterations; ++it) {
    if (loss / samples < o.tolerance || g.lpNorm<Eigen::Infinity>() < 1e-14 || mu > 1e30) break;
    Eigen::MatrixXd damped = a;
    damped.diagonal().array() += mu;
    solver.compute(damped);
    const Eigen::VectorXd h = solver.solve(-g);
    const Eigen::VectorXd trial = w + h;
    net.set_parameters(trial);
    const double trial_loss = decayed(net.loss(x, t, Loss::SquaredError), trial, o.weight_decay);
    const double predicted = 0.5 * h.dot(mu * h - g);
    const double rho = predicted > 0.0 ? (loss - trial_loss) / predicted : -1.0;
    if (rho > 0.0 && std::isfinite(trial_loss)) {
      w = trial;
      linearise();
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (stop && stop(net)) {
        ++it;
        break;
      }
    } else {
      net.set_parameters(w);
      mu *= nu;
      nu *= 2.0;
    }
  }
  net.set_parameters(w);
  result.loss = loss;
  result.iterations = it;
  return result;
}

// iRprop+ (Igel and Huesken, "Improving the Rprop learning algorithm", 2000).
TrainingResult rprop(Network& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& t, const TrainingOptions& o,
                     const std::function<bool(const Network&)>& stop) {
  constexpr double kGrow = 1.2, kShrink = 0.5, kMinStep = 1e-8, kMaxStep = 50.0, kFirstStep = 0.05;
  const double samples = double(x.rows());
  Eigen::VectorXd w = net.parameters();
  const Eigen::Index p = w.size();
  Eigen::VectorXd step = Eigen::VectorXd::Constant(p, kFirstStep);
  Eigen::VectorXd last_gradient = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd last_change = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd g;
  double last_loss = std::numeric_limits<double>::infinity();
  double loss = 0.0;
  TrainingResult result;
  int it = 0;
  for (; it < o.iterations; ++it) {
    loss = decayed(net.loss(x, t, o.loss, &g), w, o.weight_decay);
    if (o.weight_decay > 0.0) g += o.weight_decay * w;
    if (loss / samples < o.tolerance) break;
    if (it > 0 && stop && stop(net)) break;
    for (Eigen::Index i = 0; i < p; ++i) {
      const double product = last_gradient(i) * g(i);
      if (product > 0.0) {
        step(i) = std::min(step(i) * kGrow, kMaxStep);
        last_change(i) = g(i) > 0.0 ? -step(i) : step(i);
        w(i) += last_change(i);
      } else if (product < 0.0) {
        step(i) = std::max(step(i) * kShrink, kMinStep);
        if (loss > last_loss) w(i) -= last_change(i);
        last_change(i) = 0.0;
        g(i) = 0.0;
      } else {
        last_change(i) = g(i) > 0.0 ? -step(i) : (g(i) < 0.0 ? step(i) : 0.0);
        w(i) += last_change(i);
      }
    }
    last_gradient = g;
    last_loss = loss;
    net.set_parameters(w);
  }
  result.loss = decayed(net.loss(x, t, o.loss), w, o.weight_decay);
  result.iterations = it;
  return result;
}

}  // namespace

TrainingResult train_network(Network& network, const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets,
                             const TrainingOptions& options, const std::function<bool(const Network&)>& stop) {
  if (x.rows() == 0) throw std::invalid_argument("classify::train_network: no samples");
  if (options.optimizer == Optimizer::LevenbergMarquardt) {
    if (options.loss != Loss::SquaredError)
      throw std::invalid_argument("classify::train_network: Levenberg-Marquardt minimises the squared error only");
    return levenberg_marquardt(network, x, targets, options, stop);
  }
  return rprop(network, x, targets, options, stop);
}

}  // namespace visatec::classify
