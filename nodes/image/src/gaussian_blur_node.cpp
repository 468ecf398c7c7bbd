// image.GaussianBlur: stateless, so it runs concurrently.
#include <opencv2/imgproc.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::image {

namespace {

struct GaussianBlurOptions {
  double sigma = 1.0;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("sigma", &GaussianBlurOptions::sigma, "standard deviation in pixels").range(0.01, 1000.0);
  }
};

class GaussianBlurNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "any image"};
  static constexpr Output<cv::Mat> kBlurred{"image", "the smoothed image, same type"};

  static NodeSpec spec() {
    return NodeSpec("image.GaussianBlur", "Gaussian smoothing; the kernel covers +-3 sigma.")
        .ports(kImage, kBlurred)
        .options<GaussianBlurOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<GaussianBlurOptions>(); }
  void process(ProcessContext& c) override {
    cv::Mat out;
    cv::GaussianBlur(kImage(c), out, cv::Size(0, 0), options_.sigma, options_.sigma, cv::BORDER_REFLECT101);
    kBlurred.send(c, std::move(out));
  }

 private:
  GaussianBlurOptions options_;
};

}  // namespace

void add_gaussian_blur_node(Registry& registry) { registry.add<GaussianBlurNode>(); }

}  // namespace visatec::image
