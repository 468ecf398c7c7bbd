// pose.LogPolar: the log-polar estimator (seed 4.3) of a knowledge base on each image.
#include "pose_nodes.hpp"
#include "trained_estimator_node.hpp"
#include "visatec/pose/log_polar_estimator.hpp"

namespace visatec {
namespace {

struct LogPolarNode {
  using Estimator = pose::LogPolarEstimator;
  static constexpr const char* type = "pose.LogPolar";
  static constexpr const char* description =
      "The log-polar pose estimator (seed 4.3) of a knowledge base on each image: Harris points' log-polar patches "
      "matched to the training prototypes, votes in (theta, phi, alpha, x, y, scale), mean-shift; ranked 6-DOF "
      "hypotheses.";
};

}  // namespace

void add_log_polar_node(Registry& registry) { registry.add<pose::TrainedEstimatorNode<LogPolarNode>>(); }

}  // namespace visatec
