// image.Mask: stateless, so it runs concurrently.
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::image {

namespace {

class MaskNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "any image"};
  static constexpr Input<cv::Mat> kMask{"mask", "same size as the image; any type, colour masks are turned grey"};
  static constexpr Output<cv::Mat> kMasked{"image", "the masked image, same type as the input"};

  static NodeSpec spec() {
    return NodeSpec("image.Mask", "Keeps the image where the mask is non-zero and sets it to zero elsewhere.")
        .ports(kImage, kMask, kMasked)
        .concurrent();
  }
  void process(ProcessContext& c) override {
    const cv::Mat& image = kImage(c);
    cv::Mat mask = kMask(c);
    if (mask.size() != image.size())
      throw std::invalid_argument("mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                                  " but the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows));
    if (mask.channels() == 3) cv::cvtColor(mask, mask, cv::COLOR_BGR2GRAY);
    if (mask.depth() != CV_8U) cv::compare(mask, 0, mask, cv::CMP_NE);
    cv::Mat out = cv::Mat::zeros(image.size(), image.type());
    image.copyTo(out, mask);
    kMasked.send(c, std::move(out));
  }
};

}  // namespace

void add_mask_node(Registry& registry) { registry.add<MaskNode>(); }

}  // namespace visatec::image
