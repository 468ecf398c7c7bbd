#include "visatec/pose/pose_nodes.hpp"

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/pose/moments_2d.hpp"

namespace visatec {

namespace {

class Moments2DNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("pose.Moments2D",
                    "Largest bright blob on a dark background: image position, in-plane angle and a confidence "
                    "(1 inside the image, 0.3 touching its border, 0 when nothing is found).")
        .input<cv::Mat>("image", "grey or colour image")
        .output<pose::ObjectEstimate2D>("estimate", "the object estimate (found = false when none)")
        .param("threshold", -1.0, "grey level separating object and background; < 0: Otsu's method")
        .range(-1, 255)
        .param("minimum_threshold", 30.0, "with Otsu's method: the lowest threshold used, so that a dark image's "
                                          "texture is not taken for an object")
        .range(0, 255)
        .param("minimum_area", 50.0, "pixels; smaller blobs are ignored")
        .minimum(0)
        .param("maximum_area_fraction", 0.5, "blobs covering more of the image are background")
        .range(0, 1)
        .concurrent();
  }
  void open(const OpenContext& c) override {
    options_.threshold = c.params().get_float("threshold");
    options_.minimum_threshold = c.params().get_float("minimum_threshold");
    options_.minimum_area = c.params().get_float("minimum_area");
    options_.maximum_area_fraction = c.params().get_float("maximum_area_fraction");
  }
  void process(ProcessContext& c) override {
    c.output("estimate", pose::estimate_object_moments(c.input<cv::Mat>("image"), options_));
  }

 private:
  pose::Moments2DOptions options_;
};

}  // namespace

void register_pose_nodes(Registry& registry) {
  registry.add_type<pose::ObjectEstimate2D>("an object's image position, in-plane angle and confidence");
  registry.add<Moments2DNode>();
}

}  // namespace visatec
