// image.Convert: stateless, so it runs concurrently.
#include <opencv2/imgproc.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec::image {

namespace {

enum class Target { Grey, Float32, U8 };

struct ConvertOptions {
  Target to = Target::Grey;
  double scale = 1;
  double offset = 0;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("to", &ConvertOptions::to,
            "grey: one 8-bit channel; float32: value * scale + offset as CV_32F; u8: |value * scale + offset| "
            "saturated to 8 bits",
            {{"grey", Target::Grey}, {"float32", Target::Float32}, {"u8", Target::U8}});
    s.field("scale", &ConvertOptions::scale, "multiplier for float32 and u8");
    s.field("offset", &ConvertOptions::offset, "added after scaling, for float32 and u8");
  }
};

class ConvertNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "any image"};
  static constexpr Output<cv::Mat> kConverted{"image", "the converted image"};

  static NodeSpec spec() {
    return NodeSpec("image.Convert", "Converts between grey, float32 and 8-bit images.")
        .ports(kImage, kConverted)
        .options<ConvertOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<ConvertOptions>(); }
  void process(ProcessContext& c) override {
    const cv::Mat& in = kImage(c);
    cv::Mat out;
    switch (options_.to) {
      case Target::Grey:
        if (in.channels() == 3) cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
        else if (in.channels() == 4) cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
        else out = in;
        if (out.depth() != CV_8U) out.convertTo(out, CV_8U);
        break;
      case Target::Float32: in.convertTo(out, CV_32F, options_.scale, options_.offset); break;
      case Target::U8: cv::convertScaleAbs(in, out, options_.scale, options_.offset); break;
    }
    kConverted.send(c, std::move(out));
  }

 private:
  ConvertOptions options_;
};

}  // namespace

void add_convert_node(Registry& registry) { registry.add<ConvertNode>(); }

}  // namespace visatec::image
