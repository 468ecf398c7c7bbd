// A plugin with one node type, sample.Invert: what a user writes to add a node
// to visatec without touching its source.
#include <opencv2/core.hpp>

#include <visatec/engine/builtin_types.hpp>
#include <visatec/engine/plugin.hpp>

namespace {

class InvertNode : public visatec::Node {
 public:
  static visatec::NodeSpec spec() {
    return visatec::NodeSpec("sample.Invert", "Photographic negative: maximum - value (8-bit images).")
        .input<cv::Mat>("image", "an 8-bit image")
        .output<cv::Mat>("image", "the negative")
        .param("maximum", 255.0, "the value black becomes")
        .range(0, 255)
        .concurrent();
  }
  void open(const visatec::OpenContext& context) override { maximum_ = context.params().get_float("maximum"); }
  void process(visatec::ProcessContext& context) override {
    const cv::Mat& image = context.input<cv::Mat>("image");
    cv::Mat out;
    cv::subtract(cv::Scalar::all(maximum_), image, out);
    context.output("image", std::move(out));
  }

 private:
  double maximum_ = 255;
};

}  // namespace

VISATEC_PLUGIN(registry) { registry.add<InvertNode>(); }
