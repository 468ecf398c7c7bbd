// Filters: image.GaussianBlur, image.Sobel, image.Threshold, image.Mask,
// image.Convert. Each is stateless and so runs concurrently.
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "image_nodes_detail.hpp"
#include "visatec/engine/builtin_types.hpp"

namespace visatec::detail {

namespace {

class GaussianBlurNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.GaussianBlur", "Gaussian smoothing; the kernel covers +-3 sigma.")
        .input<cv::Mat>("image", "any image")
        .output<cv::Mat>("image", "the smoothed image, same type")
        .param("sigma", 1.0, "standard deviation in pixels")
        .range(0.01, 1000.0)
        .concurrent();
  }
  void open(const OpenContext& context) override { sigma_ = context.params().get_float("sigma"); }
  void process(ProcessContext& context) override {
    cv::Mat out;
    cv::GaussianBlur(context.input<cv::Mat>("image"), out, cv::Size(0, 0), sigma_, sigma_, cv::BORDER_REFLECT101);
    context.output("image", std::move(out));
  }

 private:
  double sigma_ = 1.0;
};

class SobelNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Sobel", "Sobel derivative (float32 result, signed).")
        .input<cv::Mat>("image", "any image")
        .output<cv::Mat>("image", "the derivative, CV_32F")
        .param("dx", int(1), "order of the x derivative")
        .range(0, 2)
        .param("dy", int(0), "order of the y derivative")
        .range(0, 2)
        .param("ksize", int(3), "kernel size: 1, 3, 5 or 7")
        .range(1, 7)
        .concurrent();
  }
  void open(const OpenContext& context) override {
    dx_ = int(context.params().get_int("dx"));
    dy_ = int(context.params().get_int("dy"));
    ksize_ = int(context.params().get_int("ksize"));
    if (ksize_ % 2 == 0) throw std::invalid_argument("ksize must be odd (1, 3, 5 or 7), got " + std::to_string(ksize_));
    if (dx_ + dy_ == 0) throw std::invalid_argument("dx + dy must be at least 1");
  }
  void process(ProcessContext& context) override {
    cv::Mat out;
    cv::Sobel(context.input<cv::Mat>("image"), out, CV_32F, dx_, dy_, ksize_);
    context.output("image", std::move(out));
  }

 private:
  int dx_ = 1, dy_ = 0, ksize_ = 3;
};

class ThresholdNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Threshold", "Binary mask: 255 where the (grey) value exceeds the threshold.")
        .input<cv::Mat>("image", "any image; colour is turned grey first")
        .output<cv::Mat>("mask", "CV_8U, 0 or 255")
        .param("threshold", 128.0, "the level")
        .param("invert", false, "255 where the value is at or below the threshold instead")
        .concurrent();
  }
  void open(const OpenContext& context) override {
    threshold_ = context.params().get_float("threshold");
    invert_ = context.params().get_bool("invert");
  }
  void process(ProcessContext& context) override {
    cv::Mat grey = context.input<cv::Mat>("image");
    if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
    else if (grey.channels() == 4) cv::cvtColor(grey, grey, cv::COLOR_BGRA2GRAY);
    cv::Mat mask;
    cv::compare(grey, threshold_, mask, invert_ ? cv::CMP_LE : cv::CMP_GT);
    context.output("mask", std::move(mask));
  }

 private:
  double threshold_ = 128;
  bool invert_ = false;
};

class MaskNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Mask", "Keeps the image where the mask is non-zero and sets it to zero elsewhere.")
        .input<cv::Mat>("image", "any image")
        .input<cv::Mat>("mask", "same size as the image; any type, colour masks are turned grey")
        .output<cv::Mat>("image", "the masked image, same type as the input")
        .concurrent();
  }
  void process(ProcessContext& context) override {
    const cv::Mat& image = context.input<cv::Mat>("image");
    cv::Mat mask = context.input<cv::Mat>("mask");
    if (mask.size() != image.size())
      throw std::invalid_argument("mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                                  " but the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows));
    if (mask.channels() == 3) cv::cvtColor(mask, mask, cv::COLOR_BGR2GRAY);
    if (mask.depth() != CV_8U) cv::compare(mask, 0, mask, cv::CMP_NE);
    cv::Mat out = cv::Mat::zeros(image.size(), image.type());
    image.copyTo(out, mask);
    context.output("image", std::move(out));
  }
};

class ConvertNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Convert", "Converts between grey, float32 and 8-bit images.")
        .input<cv::Mat>("image", "any image")
        .output<cv::Mat>("image", "the converted image")
        .param("to", "grey",
               "grey: one 8-bit channel; float32: value * scale + offset as CV_32F; u8: |value * scale + offset| "
               "saturated to 8 bits")
        .choices({"grey", "float32", "u8"})
        .param("scale", 1.0, "multiplier for float32 and u8")
        .param("offset", 0.0, "added after scaling, for float32 and u8")
        .concurrent();
  }
  void open(const OpenContext& context) override {
    to_ = context.params().get_string("to");
    scale_ = context.params().get_float("scale");
    offset_ = context.params().get_float("offset");
  }
  void process(ProcessContext& context) override {
    const cv::Mat& in = context.input<cv::Mat>("image");
    cv::Mat out;
    if (to_ == "grey") {
      if (in.channels() == 3) cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
      else if (in.channels() == 4) cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
      else out = in;
      if (out.depth() != CV_8U) out.convertTo(out, CV_8U);
    } else if (to_ == "float32") {
      in.convertTo(out, CV_32F, scale_, offset_);
    } else {
      cv::convertScaleAbs(in, out, scale_, offset_);
    }
    context.output("image", std::move(out));
  }

 private:
  std::string to_ = "grey";
  double scale_ = 1, offset_ = 0;
};

}  // namespace

void register_image_filter_nodes(Registry& registry) {
  registry.add<GaussianBlurNode>();
  registry.add<SobelNode>();
  registry.add<ThresholdNode>();
  registry.add<MaskNode>();
  registry.add<ConvertNode>();
}

}  // namespace visatec::detail

namespace visatec {
void register_image_nodes(Registry& registry) {
  detail::register_image_io_nodes(registry);
  detail::register_image_filter_nodes(registry);
}
}  // namespace visatec
