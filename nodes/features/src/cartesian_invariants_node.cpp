#include <string>
#include <vector>

#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/cartesian_invariants.hpp"
#include "visatec/features/point_feature_input.hpp"

namespace visatec {
namespace {

// The functions take the scales as a list; the node's only parameter.
struct CartesianInvariantsOptions {
  std::vector<double> sigmas{2.0};

  template <class Schema>
  static void describe(Schema& s) {
    s.field("sigmas", &CartesianInvariantsOptions::sigmas, "Gaussian scales, pixels").range(0.5, 100);
    s.rule("sigmas", [](const CartesianInvariantsOptions& o) -> std::string {
      return o.sigmas.empty() ? "must list at least one scale" : "";
    });
  }
};

class CartesianInvariantsNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or BGR image, 8U/16U/32F/64F"};
  static constexpr Input<Keypoints> kKeypoints{"keypoints", "where to evaluate"};
  static constexpr Output<Keypoints> kDescribed{
      "keypoints", "the input keypoints with attributes ir1..ir9 (ir1_s0.. for several sigmas)"};
  static constexpr Output<cv::Mat> kDescriptors{"descriptors", "N x (9 * scales) CV_64F, row n = keypoint n"};

  static NodeSpec spec() {
    return NodeSpec("features.CartesianInvariants",
                    "Cartesian differential invariants IR1..IR9 up to order three (seed 2.4, table 2.4) at "
                    "each keypoint and scale, from sigma-normalised Gaussian derivatives")
        .ports(kImage, kKeypoints, kDescribed, kDescriptors)
        .options<CartesianInvariantsOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { sigmas_ = c.options<CartesianInvariantsOptions>().sigmas; }
  void process(ProcessContext& c) override {
    const cv::Mat grey = features::to_grey_double(kImage(c), "features.CartesianInvariants input 'image'");
    const Keypoints& keypoints = kKeypoints(c);
    cv::Mat descriptors = features::cartesian_invariant_descriptors(grey, keypoints, sigmas_);
    kDescribed.send(c, features::with_cartesian_invariants(keypoints, descriptors, sigmas_));
    kDescriptors.send(c, std::move(descriptors));
  }

 private:
  std::vector<double> sigmas_;
};

}  // namespace

void add_cartesian_invariants_node(Registry& registry) { registry.add<CartesianInvariantsNode>(); }

}  // namespace visatec
