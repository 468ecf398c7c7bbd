#include "features_nodes.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"

namespace visatec {
namespace {

class TensorDoubletsNode : public Node {
 public:
  static constexpr Input<features::SceneTensorFeatures> kFeatures{"features", "from features.SceneTensor2D"};
  static constexpr Output<features::TensorDoublets> kDoublets{"doublets", "the doublets"};

  static NodeSpec spec() {
    return NodeSpec("features.TensorDoublets",
                    "Tensor doublets (seed 2.1.6): each feature joined with its nearest; invariants alpha1, alpha2, "
                    "beta1, beta2 and the pair's gamma (distance) and phi (direction)")
        .ports(kFeatures, kDoublets)
        .options<features::TensorDoubletOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<features::TensorDoubletOptions>(); }
  void process(ProcessContext& c) override { kDoublets.send(c, features::tensor_doublets(kFeatures(c), options_)); }

 private:
  features::TensorDoubletOptions options_;
};

}  // namespace

void add_tensor_doublets_node(Registry& registry) { registry.add<TensorDoubletsNode>(); }

}  // namespace visatec
