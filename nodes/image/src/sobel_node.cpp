// image.Sobel: stateless, so it runs concurrently.
#include <opencv2/imgproc.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::image {

namespace {

struct SobelOptions {
  int dx = 1;
  int dy = 0;
  int ksize = 3;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("dx", &SobelOptions::dx, "order of the x derivative").range(0, 2);
    s.field("dy", &SobelOptions::dy, "order of the y derivative").range(0, 2);
    // 1 is a 3x1 (or 1x3) kernel without smoothing; orders up to 2 fit every size.
    s.field("ksize", &SobelOptions::ksize, "kernel size").choices({1, 3, 5, 7});
    s.rule("dx", [](const SobelOptions& o) -> std::string {
      return o.dx + o.dy == 0 ? "dx + dy must be at least 1 (both are 0)" : "";
    });
  }
};

class SobelNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "any image"};
  static constexpr Output<cv::Mat> kDerivative{"image", "the derivative, CV_32F"};

  static NodeSpec spec() {
    return NodeSpec("image.Sobel", "Sobel derivative (float32 result, signed).")
        .ports(kImage, kDerivative)
        .options<SobelOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<SobelOptions>(); }
  void process(ProcessContext& c) override {
    cv::Mat out;
    cv::Sobel(kImage(c), out, CV_32F, options_.dx, options_.dy, options_.ksize);
    kDerivative.send(c, std::move(out));
  }

 private:
  SobelOptions options_;
};

}  // namespace

void add_sobel_node(Registry& registry) { registry.add<SobelNode>(); }

}  // namespace visatec::image
