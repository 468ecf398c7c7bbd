#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/harris.hpp"
#include "visatec/features/point_feature_input.hpp"

namespace visatec {
namespace {

class HarrisNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or BGR image, 8U/16U/32F/64F"};
  static constexpr Output<Keypoints> kKeypoints{"keypoints", "corners, strongest first; response = det - k trace^2"};

  static NodeSpec spec() {
    return NodeSpec("features.Harris",
                    "Harris corners (seed 2.3/2.8): Gaussian derivatives, Gaussian or box window, threshold "
                    "relative to the strongest response, non-maximum suppression, optional sub-pixel fit")
        .ports(kImage, kKeypoints)
        .options<features::HarrisOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<features::HarrisOptions>(); }
  void process(ProcessContext& c) override {
    const cv::Mat grey = features::to_grey_double(kImage(c), "features.Harris input 'image'");
    kKeypoints.send(c, features::harris_corners(grey, options_));
  }

 private:
  features::HarrisOptions options_;
};

}  // namespace

void add_harris_node(Registry& registry) { registry.add<HarrisNode>(); }

}  // namespace visatec
