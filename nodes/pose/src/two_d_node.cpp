// pose.TwoD: the 2D algorithm (seed 6.2) of a knowledge base on each image.
#include "pose_nodes.hpp"
#include "trained_estimator_node.hpp"
#include "visatec/pose/two_d_estimator.hpp"

namespace visatec {
namespace {

struct TwoDNode {
  using Estimator = pose::TwoDEstimator;
  static constexpr const char* type = "pose.TwoD";
  static constexpr const char* description =
      "The 2D algorithm (seed 6.2) of a knowledge base on each image: in-plane rotation and image position against "
      "the one trained view (the optimal view for state 4), with a fit value as confidence; cMo from that view.";
};

}  // namespace

void add_two_d_node(Registry& registry) { registry.add<pose::TrainedEstimatorNode<TwoDNode>>(); }

}  // namespace visatec
