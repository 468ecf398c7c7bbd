#pragma once
// Back-propagation training of a Network on a whole training set at once.
// Levenberg-Marquardt takes Gauss-Newton steps from the back-propagated
// Jacobian of the squared error (the usual choice for small networks);
// iRprop+ (Igel and Huesken) steps each weight by the sign of its
// back-propagated gradient, for either loss.
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "visatec/classify/network.hpp"

namespace visatec::classify {

enum class Optimizer { LevenbergMarquardt, Rprop };

struct TrainingOptions {
  Optimizer optimizer = Optimizer::LevenbergMarquardt;
  Loss loss = Loss::SquaredError;  // Levenberg-Marquardt: squared error only
  int iterations = 300;
  // Added to the loss as 1/2 weight_decay |w|^2.
  double weight_decay = 0.0;
  // Stops when the loss per sample falls below this.
  double tolerance = 1e-8;
};

struct TrainingResult {
  double loss = 0.0;  // the final loss, summed over samples, with weight decay
  int iterations = 0;
};

// Trains `network` in place. `stop` (optional) is asked after each iteration
// whether the network is good enough already.
TrainingResult train_network(Network& network, const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets,
                             const TrainingOptions& options,
                             const std::function<bool(const Network&)>& stop = {});

}  // namespace visatec::classify
