#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/orientation_tensor.hpp"

namespace visatec {
namespace {

class OrientationTensorNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or colour image (8-bit scaled to [0, 1])"};
  static constexpr Output<cv::Mat> kTensor{"tensor",
                                           "CV_32FC3 (a, b, c), T = [a b; b c], a = Ix^2, b = Ix Iy, c = Iy^2"};

  static NodeSpec spec() {
    return NodeSpec("features.OrientationTensor",
                    "Orientation tensor: outer product of Gaussian-derivative gradients, integrated with a Gaussian")
        .ports(kImage, kTensor)
        .options<features::OrientationTensorOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<features::OrientationTensorOptions>(); }
  void process(ProcessContext& c) override { kTensor.send(c, features::orientation_tensor(kImage(c), options_)); }

 private:
  features::OrientationTensorOptions options_;
};

}  // namespace

void add_orientation_tensor_node(Registry& registry) { registry.add<OrientationTensorNode>(); }

}  // namespace visatec
