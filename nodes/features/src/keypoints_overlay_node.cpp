#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/keypoint_overlay.hpp"
#include "visatec/features/tensor_doublets.hpp"

namespace visatec {
namespace {

class OverlayNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or colour image"};
  static constexpr Input<Keypoints> kKeypoints{"keypoints",
                                               "keypoints; line<k>_direction attributes are drawn as rays"};
  static constexpr OptionalInput<features::TensorDoublets> kDoublets{"doublets",
                                                                     "doublets, drawn as connecting segments"};
  static constexpr Output<cv::Mat> kDrawing{"image", "BGR 8-bit drawing"};

  static NodeSpec spec() {
    return NodeSpec("features.KeypointsOverlay", "Draws keypoints, their line segments and tensor doublets on the image")
        .ports(kImage, kKeypoints, kDoublets, kDrawing)
        .options<features::KeypointOverlayOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<features::KeypointOverlayOptions>(); }
  void process(ProcessContext& c) override {
    kDrawing.send(c, features::draw_keypoint_overlay(kImage(c), kKeypoints(c), kDoublets.get(c), options_));
  }

 private:
  features::KeypointOverlayOptions options_;
};

}  // namespace

void add_keypoints_overlay_node(Registry& registry) { registry.add<OverlayNode>(); }

}  // namespace visatec
