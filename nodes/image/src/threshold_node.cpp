// image.Threshold: stateless, so it runs concurrently.
#include <opencv2/imgproc.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::image {

namespace {

struct ThresholdOptions {
  double threshold = 128;
  bool invert = false;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("threshold", &ThresholdOptions::threshold, "the level");
    s.field("invert", &ThresholdOptions::invert, "255 where the value is at or below the threshold instead");
  }
};

class ThresholdNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "any image; colour is turned grey first"};
  static constexpr Output<cv::Mat> kMask{"mask", "CV_8U, 0 or 255"};

  static NodeSpec spec() {
    return NodeSpec("image.Threshold", "Binary mask: 255 where the (grey) value exceeds the threshold.")
        .ports(kImage, kMask)
        .options<ThresholdOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<ThresholdOptions>(); }
  void process(ProcessContext& c) override {
    cv::Mat grey = kImage(c);
    if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
    else if (grey.channels() == 4) cv::cvtColor(grey, grey, cv::COLOR_BGRA2GRAY);
    cv::Mat mask;
    cv::compare(grey, options_.threshold, mask, options_.invert ? cv::CMP_LE : cv::CMP_GT);
    kMask.send(c, std::move(mask));
  }

 private:
  ThresholdOptions options_;
};

}  // namespace

void add_threshold_node(Registry& registry) { registry.add<ThresholdNode>(); }

}  // namespace visatec::image
