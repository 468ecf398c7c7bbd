// pose.Moments2D: the largest bright blob, over pose::estimate_object_moments.
#include "pose_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/pose/moments_2d.hpp"

namespace visatec {

namespace {

class Moments2DNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or colour image"};
  static constexpr Output<ObjectEstimate2D> kEstimate{"estimate",
                                                            "the object estimate (found = false when none)"};

  static NodeSpec spec() {
    return NodeSpec("pose.Moments2D",
                    "Largest bright blob on a dark background: image position, in-plane angle and a confidence "
                    "(1 inside the image, 0.3 touching its border, 0 when nothing is found).")
        .ports(kImage, kEstimate)
        .options<pose::Moments2DOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<pose::Moments2DOptions>(); }
  void process(ProcessContext& c) override { kEstimate.send(c, pose::estimate_object_moments(kImage(c), options_)); }

 private:
  pose::Moments2DOptions options_;
};

}  // namespace

void add_moments_2d_node(Registry& registry) { registry.add<Moments2DNode>(); }

}  // namespace visatec
