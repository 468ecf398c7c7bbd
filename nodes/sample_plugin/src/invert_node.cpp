// A plugin with one node type, sample.Invert: what a user writes to add a node
// to visatec without touching its source.
#include <opencv2/core.hpp>

#include <visatec/engine/builtin_types.hpp>
#include <visatec/engine/plugin.hpp>

namespace {

struct InvertOptions {
  double maximum = 255;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("maximum", &InvertOptions::maximum, "the value black becomes").range(0, 255);
  }
};

class InvertNode : public visatec::Node {
 public:
  static constexpr visatec::Input<cv::Mat> kImage{"image", "an 8-bit image"};
  static constexpr visatec::Output<cv::Mat> kNegative{"image", "the negative"};

  static visatec::NodeSpec spec() {
    return visatec::NodeSpec("sample.Invert", "Photographic negative: maximum - value (8-bit images).")
        .ports(kImage, kNegative)
        .options<InvertOptions>()
        .concurrent();
  }
  void open(const visatec::OpenContext& c) override { options_ = c.options<InvertOptions>(); }
  void process(visatec::ProcessContext& c) override {
    cv::Mat out;
    cv::subtract(cv::Scalar::all(options_.maximum), kImage(c), out);
    kNegative.send(c, std::move(out));
  }

 private:
  InvertOptions options_;
};

}  // namespace

VISATEC_PLUGIN(registry) { registry.add<InvertNode>(); }
