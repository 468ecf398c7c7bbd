// pose.Tensor: the tensor-doublet estimator (seed 4.2) of a knowledge base on each image.
#include "pose_nodes.hpp"
#include "trained_estimator_node.hpp"
#include "visatec/pose/tensor_estimator.hpp"

namespace visatec {
namespace {

struct TensorNode {
  using Estimator = pose::TensorEstimator;
  static constexpr const char* type = "pose.Tensor";
  static constexpr const char* description =
      "The tensor-doublet pose estimator (seed 4.2) of a knowledge base on each image: scene-tensor doublets matched "
      "to the training prototypes, eq. 4.10 votes in (theta, phi, alpha, x, y, scale), mean-shift; ranked 6-DOF "
      "hypotheses.";
};

}  // namespace

void add_tensor_node(Registry& registry) { registry.add<pose::TrainedEstimatorNode<TensorNode>>(); }

}  // namespace visatec
